// Robot's batches (spec/CONVENTIONS.md §14): how N configurations are split into packs of the
// active level's lanes and blocks of packs for the threads of ThreadPool::shared(), the rest
// taking the single path, and when the results are streamed past the caches; the frames on
// links in blocks of configurations the same way. Each thread keeps its buffers from one batch
// to the next (thread_local). robot.hpp includes this file at its end; it is not meant to be
// included alone.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "../kernel/buffers.hpp"
#include "../simd.hpp"
#include "../thread_pool.hpp"

namespace diffkin {

inline void Robot::jacobians_batch(const double* Q, std::size_t N, Frame frame, const std::vector<FrameOnLink>& frames,
                                   double* J_out, double* T_out, Order order, int threads) const {
  check_batch(Q, N);
  check_frames(frames);
  const std::size_t n = std::size_t(dof()), count = frames.size();
  const auto run = [&](std::size_t first, std::size_t last) {
    thread_local std::unique_ptr<kernel::LinkBuffers> kept;
    if (!kept || kept->n != chain_size()) kept = std::make_unique<kernel::LinkBuffers>(chain_size());
    kernel::SingleBuffers& values = kept_single();
    for (std::size_t k = first; k < last; ++k) {
      jacobians_of(Q + k * n, frame, values, *kept, frames, J_out + k * count * 6 * n,
                   T_out ? T_out + k * count * 16 : nullptr, order);
    }
  };
  ThreadPool& pool = ThreadPool::shared();
  std::size_t workers = threads > 0 ? std::size_t(threads) : pool.threads();
  workers = std::max<std::size_t>(1, std::min({workers, pool.threads(), N * count / 512}));
  if (workers == 1) {
    run(0, N);
    return;
  }
  const std::size_t block = 16;
  std::atomic<std::size_t> next{0};
  pool.run(
      workers,
      [&](std::size_t) {
        for (std::size_t b; (b = next.fetch_add(1, std::memory_order_relaxed)) * block < N;)
          run(b * block, std::min(N, (b + 1) * block));
      },
      N >= 256 || pool.warm());
}

inline void Robot::fk_batch(const double* Q, std::size_t N, double* T_out, int threads) const {
  batch(Q, N, Frame::Space, Order::WV, nullptr, T_out, threads);
}

inline void Robot::jacobian_batch(const double* Q, std::size_t N, Frame frame, double* J_out, double* T_out,
                                  Order order, int threads) const {
  batch(Q, N, frame, order, J_out, T_out, threads);
}

inline void Robot::check_batch(const double* Q, std::size_t N) const {
  const int n = dof();
  if (kernel::active().all_within(Q, N * std::size_t(n), kMaxJointValue)) return;
  for (std::size_t k = 0; k < N; ++k) {
    for (int j = 0; j < n; ++j) {
      if (std::abs(Q[k * n + j]) <= kMaxJointValue) continue;
      refuse_value(Q[k * n + j], "q[" + std::to_string(k) + "][" + std::to_string(j) + "]");
    }
  }
}

inline void Robot::batch(const double* Q, std::size_t N, Frame frame, Order order, double* J_out, double* T_out,
                         int threads) const {
  const int n = dof();
  const kernel::Level& level = kernel::active();
  check_batch(Q, N);
  const std::size_t lanes = std::size_t(level.lanes);
  const std::size_t packs = N / lanes;  // whole packs; the rest of N goes through the single path
  kernel::BatchJob job;
  job.Q = Q, job.N = N, job.order = order, job.J = J_out, job.T = T_out;
  job.stream = N * sizeof(double) * ((J_out ? 6 * n : 0) + (T_out ? 16 : 0)) > kernel::stream_threshold();
  if (packs == 0) {  // a few configurations: the single path on this thread's kept buffers
    for (std::size_t k = 0; k < N; ++k) evaluate_one(level, Q + k * n, k, frame, order, J_out, T_out, kept_single());
    return;
  }
  ThreadPool& pool = ThreadPool::shared();
  std::size_t workers = threads > 0 ? std::size_t(threads) : pool.threads();
  workers = std::max<std::size_t>(1, std::min({workers, pool.threads(), N / 256}));  // >= 256 configurations each
  const auto run = [&](std::size_t first_pack, std::size_t last_pack) {
    thread_local std::unique_ptr<kernel::BatchBuffers> kept;  // per thread, made again only for a larger robot
    if (!kept || kept->chain_capacity < chain_size() || kept->dof_capacity < n) {
      kept = std::make_unique<kernel::BatchBuffers>(chain_size(), n);
    }
    level.evaluate_batch(chain_, frame, job, first_pack, last_pack, *kept);
  };
  const auto rest = [&] {
    for (std::size_t k = packs * lanes; k < N; ++k)
      evaluate_one(level, Q + k * n, k, frame, order, J_out, T_out, kept_single());
  };
  if (workers == 1) {
    run(0, packs);
    rest();
    return;
  }
  // The threads take blocks of packs in turn until none is left, so that a worker that
  // wakes late takes less, or none. A sleeping worker takes tens of microseconds to wake
  // (ThreadPool): worth it for a long batch, or where batches follow each other and the
  // workers then spin between them.
  const bool wake = N >= 2048 || pool.warm();
  const std::size_t block = 128 / lanes;  // 128 configurations
  const std::size_t blocks = (packs + block - 1) / block;
  std::atomic<std::size_t> next_block{0};
  pool.run(
      workers,
      [&](std::size_t task) {
        for (std::size_t b; (b = next_block.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
          run(b * block, std::min(packs, (b + 1) * block));
        }
        if (task == 0) rest();
      },
      wake);
}

inline kernel::SingleBuffers& Robot::kept_single() const {
  thread_local std::unique_ptr<kernel::SingleBuffers> kept;
  if (!kept || kept->chain_size() != chain_size()) kept = std::make_unique<kernel::SingleBuffers>(chain_size());
  return *kept;
}

inline void Robot::evaluate_one(const kernel::Level& level, const double* q, std::size_t k, Frame frame, Order order,
                                double* J_out, double* T_out, kernel::SingleBuffers& b) const {
  const int n = dof();
  level.evaluate_one(chain_, q, J_out ? &frame : nullptr, b);
  if (J_out) write_columns(b, order, J_out + 6 * n * k);
  if (T_out) kernel::store_pose(b.T_w_e, T_out + 16 * k);
}

inline void Robot::write_columns(const kernel::SingleBuffers& b, Order order, double* J) const {
  const int n = dof();
  const int row_w = order == Order::WV ? ANGULAR : LINEAR;
  const int row_v = order == Order::WV ? LINEAR : ANGULAR;
  if (chain_.has_mimic) std::fill(J, J + 6 * n, 0.0);
  for (int i = 0; i < chain_size(); ++i) {
    const double* w = &b.columns[6 * i];
    const int col = chain_.variable[i];
    const double m = chain_.has_mimic ? chain_.multiplier[i] : 1.0;
    for (int k = 0; k < 3; ++k) {
      double& J_w = J[(row_w + k) * n + col];
      double& J_v = J[(row_v + k) * n + col];
      J_w = chain_.has_mimic ? J_w + m * w[k] : w[k];
      J_v = chain_.has_mimic ? J_v + m * w[3 + k] : w[3 + k];
    }
  }
}

}  // namespace diffkin
