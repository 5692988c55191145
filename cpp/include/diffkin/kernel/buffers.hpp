// diffkin::kernel: what the evaluations of every SIMD level read and write, level-neutral
// plain memory: one configuration's buffers (a Workspace holds them), a batch's job, and the
// per-thread buffers of the batched kernel.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../types.hpp"
#include "chain.hpp"

namespace diffkin {
namespace kernel {

/// The widest pack of any level (AVX-512: 8 doubles); buffers are sized for it, so that every
/// level can use them.
inline constexpr int kMaxLanes = 8;

/// n rounded up to whole packs of the widest level.
inline int padded(int n) { return (n + kMaxLanes - 1) / kMaxLanes * kMaxLanes; }

/// The buffers of one configuration's evaluation, per chain joint.
struct SingleBuffers {
  explicit SingleBuffers(int chain_size)
      : value(padded(chain_size), 0.0),
        angle(value.size(), 0.0),
        sin(value.size()),
        cos(value.size()),
        axes(3 * chain_size),
        origins(3 * chain_size),
        columns(6 * chain_size) {}
  int chain_size() const { return static_cast<int>(axes.size() / 3); }
  std::vector<double> value, angle, sin, cos;  // joint value, theta0 + value; padded with zeros
  std::vector<double> axes, origins;           // z and origin of joint frame i, world coordinates, 3 per joint
  std::vector<double> columns;                 // Jacobian column i as (w, v), 6 per joint
  Pose<double> T_w_e{};
};

/// One batch: Q row-major (N, dof); J row-major (N, 6, dof) and T row-major (N, 4, 4) where
/// not null; results written with non-temporal stores where stream is set and the level has them.
struct BatchJob {
  const double* Q = nullptr;
  std::size_t N = 0;
  Order order = Order::WV;
  double* J = nullptr;
  double* T = nullptr;
  bool stream = false;
};

/// The batched kernel's buffers, one set per thread: the joints' packs, and each pack's
/// results as rows of packs (64-byte aligned) before they go to their configurations.
/// Sized for kMaxLanes lanes.
struct BatchBuffers {
  BatchBuffers(int chain_size, int dof)
      : chain_capacity(chain_size),
        dof_capacity(dof),
        value(packs(chain_size)),
        sin(packs(chain_size)),
        cos(packs(chain_size)),
        axes(packs(3 * chain_size)),
        origins(packs(3 * chain_size)),
        q_rows(packs(padded(dof))),
        jacobian_rows(packs(padded(6 * dof))),
        stage(packs(std::max(6 * dof, 16))) {}

  struct AlignedDelete {
    void operator()(double* p) const { ::operator delete[](p, std::align_val_t(64)); }
  };
  using Rows = std::unique_ptr<double[], AlignedDelete>;

  /// count packs of kMaxLanes doubles, zeros, 64-byte aligned.
  static Rows packs(int count) {
    const std::size_t n = std::size_t(count) * kMaxLanes;
    Rows rows(static_cast<double*>(::operator new[](n * sizeof(double), std::align_val_t(64))));
    std::fill(rows.get(), rows.get() + n, 0.0);
    return rows;
  }

  int chain_capacity, dof_capacity;  // the largest robot these buffers serve
  Rows value, sin, cos, axes, origins;
  Rows q_rows;         // row j = joint value j of the pack's configurations
  Rows jacobian_rows;  // row r = J's entry r of the row-major 6 x dof Jacobian
  Rows stage;          // the pack's results as they go to memory, where they are streamed
};

/// The size of a batch's results beyond which they are written with non-temporal stores:
/// DIFFKIN_STREAM_BYTES where set, else a quarter of the level-3 cache of CPU 0 as Linux gives
/// it, at most 8 MiB (8 MiB where Linux does not say). Below it the results stay in the caches
/// for the caller. Beyond it the caches cannot hold them, and the transposes' stores, which
/// jump between configurations, wait on memory line by line (an AMD EPYC with 32 MB of L3:
/// 23 ns a UR5 configuration at 6.8 MB of results, 55 at 27 MB, 30 streamed). The cap is
/// there because virtual machines report the host's cache, or more (480 MiB on an Intel Xeon
/// whose results of 75 MB took 78 ns a configuration unstreamed). Throws Error(out_of_range)
/// while DIFFKIN_STREAM_BYTES is not a whole number of bytes.
inline std::size_t stream_threshold() {
  static const std::size_t bytes = [] {
    if (const char* text = std::getenv("DIFFKIN_STREAM_BYTES"); text && *text) {
      char* end = nullptr;
      errno = 0;
      const unsigned long long value = std::strtoull(text, &end, 10);
      if (text[0] < '0' || text[0] > '9' || *end != '\0' || errno == ERANGE) {
        throw Error(errc::out_of_range,
                    std::string("DIFFKIN_STREAM_BYTES: expected a whole number of bytes, got \"") + text + "\"");
      }
      return std::size_t(value);
    }
    constexpr std::size_t kCap = std::size_t(8) << 20;
    std::ifstream file("/sys/devices/system/cpu/cpu0/cache/index3/size");
    std::size_t size = 0;
    std::string unit;
    if (file >> size) {
      file >> unit;  // "32768K"
      size *= unit == "K" ? 1024 : unit == "M" ? 1024 * 1024 : 1;
    }
    return size > 0 ? std::min(size / 4, kCap) : kCap;
  }();
  return bytes;
}

}  // namespace kernel
}  // namespace diffkin
