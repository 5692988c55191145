// diffkin's shared vocabulary: the halves of a twist, their order, and the frame of a
// Jacobian. Conventions: spec/CONVENTIONS.md §2 and §4; ids: spec/names.json.
#pragma once

#include "names.hpp"

namespace diffkin {

/// Offsets of the halves of a twist in order (omega, v).
inline constexpr int ANGULAR = 0;
inline constexpr int LINEAR = 3;

/// The frame of a Jacobian (spec/CONVENTIONS.md §4).
enum class Frame { Space, Body, Hybrid };

inline constexpr Names<Frame, 3> frame_names{
    errc::unknown_frame, {{{Frame::Space, "space"}, {Frame::Body, "body"}, {Frame::Hybrid, "hybrid"}}}};

/// The order of a twist's halves: WV = (omega, v), VW = (v, omega).
enum class Order { WV, VW };

inline constexpr Names<Order, 2> order_names{errc::unknown_order, {{{Order::WV, "wv"}, {Order::VW, "vw"}}}};

/// A SIMD level of the kernel, lowest first (spec/CONVENTIONS.md §14): one double at a time,
/// x86-64's baseline SSE2 (2 doubles a register), AVX2 with FMA (4), AVX-512 F, DQ and VL (8).
enum class SimdLevel { Scalar, SSE2, AVX2, AVX512 };

}  // namespace diffkin
