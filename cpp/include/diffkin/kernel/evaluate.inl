// The evaluations of one level of the kernel (kernel/levels.hpp includes this file once per
// level, inside that level's namespace and target, and puts these functions in the level's
// table, kernel::Level): one configuration, and packs of kLanes configurations of a batch.
// No include guard: it is meant to be included once per level.

/// One configuration q (chain.dof values): the joint values, their sines and cosines, the
/// walk, the end-effector pose in b.T_w_e and, where frame is given, each chain joint's
/// Jacobian column in that frame in b.columns (w then v, 6 per chain joint).
inline void evaluate_one(const Chain& chain, const double* q, const Frame* frame, SingleBuffers& b) {
  const int n = chain.size();
  for (int i = 0; i < n; ++i) {
    b.value[i] = chain.multiplier[i] * q[chain.variable[i]] + chain.offset[i];
    b.angle[i] = chain.kind[i] == Chain::Prismatic ? 0.0 : b.value[i] + chain.batch_link[i].theta0;
  }
  sincos_padded(b.angle.data(), b.sin.data(), b.cos.data(), n);
  b.T_w_e = forward<0>(chain, b.value.data(), b.sin.data(), b.cos.data(), b.axes.data(), b.origins.data());
  if (!frame) return;
  for (int i = 0; i < n; ++i) {
    double* w = b.columns.data() + 6 * i;
    column(chain, i, *frame, &b.axes[3 * i], &b.origins[3 * i], b.T_w_e, w, w + 3);
  }
}

/// Whether all of x[0 .. count) are finite and at most `bound` in magnitude: x * 0 is 0 for
/// a finite x and NaN otherwise, and the largest |x| is kept beside, a pack at a time in four
/// independent sums and maxima.
inline bool all_within(const double* x, std::size_t count, double bound) {
  Pack sum[4] = {0.0, 0.0, 0.0, 0.0}, top[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = 0;
  for (; i + 4 * kLanes <= count; i += 4 * kLanes) {
    for (int k = 0; k < 4; ++k) {
      const Pack value = loadu_pack(x + i + k * kLanes);
      sum[k] += value * 0.0;
      top[k] = max_of(top[k], abs_of(value));
    }
  }
  double rest = 0.0, rest_top = 0.0;
  for (; i < count; ++i) {
    rest += x[i] * 0.0;
    rest_top = std::abs(x[i]) > rest_top ? std::abs(x[i]) : rest_top;
  }
  return rest == 0.0 && rest_top <= bound && all_at_most(abs_of((sum[0] + sum[1]) + (sum[2] + sum[3])), 0.0) &&
         all_at_most(max_of(max_of(top[0], top[1]), max_of(top[2], top[3])), bound);
}

/// kLanes configurations from k0 on, their results written in place or, where the
/// streams are given, to them. kJoints is the chain's length where it is known when compiled
/// (a chain of kJoints joints, no mimic joints), 0 where it is not.
template <Frame kFrame, int kJoints>
DIFFKIN_KERNEL_INLINE void evaluate_pack(const Chain& chain, const BatchJob& job, std::size_t k0, LineStream* J_stream,
                                         LineStream* T_stream, BatchBuffers& b) {
  const int n = kJoints ? kJoints : chain.dof, m = kJoints ? kJoints : chain.size();
  Pack* const value = reinterpret_cast<Pack*>(b.value.get());
  Pack* const sines = reinterpret_cast<Pack*>(b.sin.get());
  Pack* const cosines = reinterpret_cast<Pack*>(b.cos.get());
  Pack* const axes = reinterpret_cast<Pack*>(b.axes.get());
  Pack* const origins = reinterpret_cast<Pack*>(b.origins.get());
  gather_lanes(job.Q + k0 * n, n, b.q_rows.get());
  // The joint values, and the angles theta0 + value in sines until sincos turns them into
  // sines (a prismatic joint's angle is 0, its sine and cosine unused), in pairs.
  Pack widest = 0.0;
  DIFFKIN_KERNEL_UNROLL
  for (int i = 0; i < m; ++i) {
    // Without mimic joints (kJoints) the chain's joints are q's entries in order.
    const Pack q = load_pack(b.q_rows.get() + (kJoints ? i : chain.variable[i]) * kLanes);
    value[i] = !kJoints && chain.has_mimic ? chain.multiplier[i] * q + chain.offset[i] : q;
    const BatchLink& link = chain.batch_link[i];
    sines[i] = link.steps & BatchLink::kTurnJoint ? value[i] + link.theta0 : Pack(0.0);
    widest = max_of(widest, abs_of(sines[i]));
  }
  int i = 0;
  DIFFKIN_KERNEL_UNROLL
  for (; i + 2 <= m; i += 2) {
    const Pack angles[2] = {sines[i], sines[i + 1]};
    sincos_group<2>(angles, sines + i, cosines + i);
  }
  if (i < m) {
    const Pack angle = sines[i];
    sincos(angle, sines[i], cosines[i]);
  }
  if (any_above(widest, kSincosRange)) {
    for (int i = 0; i < m; ++i) {
      if (!(chain.batch_link[i].steps & BatchLink::kTurnJoint)) continue;
      for (int l = 0; l < kLanes; ++l) {
        const double angle = lane(value[i], l) + chain.batch_link[i].theta0;
        if (std::abs(angle) <= kSincosRange) continue;
        set_lane(sines[i], l, std::sin(angle));
        set_lane(cosines[i], l, std::cos(angle));
      }
    }
  }
  Needs needs;
  needs.R = job.T || kFrame == Frame::Body;
  needs.p = job.T || kFrame != Frame::Space;
  const Pose<Pack> E = forward<kJoints>(chain, value, sines, cosines, axes, origins, needs);
  if (job.T) {
    store_poses(E, T_stream ? b.stage.get() : job.T + 16 * k0);
    if (T_stream) T_stream->write(b.stage.get(), 16 * kLanes);
  }
  if (!job.J) return;
  // Each Jacobian entry goes to a row of the pack's block, then transpose_lanes gives each
  // lane's block to its configuration.
  const int row_w = job.order == Order::WV ? ANGULAR : LINEAR;
  const int row_v = job.order == Order::WV ? LINEAR : ANGULAR;
  double* rows = b.jacobian_rows.get();
  const std::ptrdiff_t row_stride = std::ptrdiff_t(n) * kLanes;  // from J(r, c) to J(r + 1, c)
  double* const J_w = rows + row_w * row_stride;
  double* const J_v = rows + row_v * row_stride;
  // Two loops, not one test inside: the test costs the loop a third of its speed.
  if (!chain.has_mimic) {
    DIFFKIN_KERNEL_UNROLL
    for (int i = 0; i < m; ++i) {
      Pack w[3], v[3];
      column(chain, i, kFrame, &axes[3 * i], &origins[3 * i], E, w, v);
      for (int k = 0; k < 3; ++k) {
        store_pack(w[k], J_w + i * kLanes + k * row_stride);
        store_pack(v[k], J_v + i * kLanes + k * row_stride);
      }
    }
  } else {
    std::fill(rows, rows + 6 * row_stride, 0.0);
    for (int i = 0; i < m; ++i) {
      Pack w[3], v[3];
      column(chain, i, kFrame, &axes[3 * i], &origins[3 * i], E, w, v);
      double* const at_w = J_w + chain.variable[i] * kLanes;
      double* const at_v = J_v + chain.variable[i] * kLanes;
      for (int k = 0; k < 3; ++k) {
        store_pack(load_pack(at_w + k * row_stride) + chain.multiplier[i] * w[k], at_w + k * row_stride);
        store_pack(load_pack(at_v + k * row_stride) + chain.multiplier[i] * v[k], at_v + k * row_stride);
      }
    }
  }
  transpose_lanes(rows, 6 * n, J_stream ? b.stage.get() : job.J + 6 * n * k0);
  if (J_stream) J_stream->write(b.stage.get(), std::size_t(6 * n) * kLanes);
}

/// The packs first .. last (configurations kLanes first on), in frame kFrame, for a chain of
/// kJoints joints (0: any); the loop is here, and the pack inlined, so that what the packs
/// share is read once. With job.stream, the results go out through b.stage and non-temporal
/// stores (LineStream).
template <Frame kFrame, int kJoints>
void evaluate_packs(const Chain& chain, const BatchJob& job, std::size_t first, std::size_t last, BatchBuffers& b) {
  const std::size_t k0 = first * kLanes;
  LineStream* J_stream = nullptr;
  LineStream* T_stream = nullptr;
  alignas(LineStream) unsigned char J_place[sizeof(LineStream)], T_place[sizeof(LineStream)];
  if (kStreams && job.stream && job.J) J_stream = new (J_place) LineStream(job.J + std::size_t(6 * chain.dof) * k0);
  if (kStreams && job.stream && job.T) T_stream = new (T_place) LineStream(job.T + 16 * k0);
  for (std::size_t pack = first; pack < last; ++pack) {
    evaluate_pack<kFrame, kJoints>(chain, job, pack * kLanes, J_stream, T_stream, b);
  }
  if (J_stream) J_stream->finish();
  if (T_stream) T_stream->finish();
}

/// evaluate_packs in frame kFrame, compiled for the chain's length where it is 6 or 7 (most
/// arms) and has no mimic joints: the loops over the joints then unroll, which takes a fifth
/// off the time of a UR5 pack with AVX2 (31 to 25 ns a configuration).
template <Frame kFrame>
void evaluate_packs_of(const Chain& chain, const BatchJob& job, std::size_t first, std::size_t last, BatchBuffers& b) {
  const bool plain = !chain.has_mimic && chain.dof == chain.size();
  if (plain && chain.size() == 6)
    evaluate_packs<kFrame, 6>(chain, job, first, last, b);
  else if (plain && chain.size() == 7)
    evaluate_packs<kFrame, 7>(chain, job, first, last, b);
  else
    evaluate_packs<kFrame, 0>(chain, job, first, last, b);
}

/// evaluate_packs in the given frame.
inline void evaluate_batch(const Chain& chain, Frame frame, const BatchJob& job, std::size_t first, std::size_t last,
                           BatchBuffers& b) {
  switch (frame) {
    case Frame::Space:
      evaluate_packs_of<Frame::Space>(chain, job, first, last, b);
      break;
    case Frame::Body:
      evaluate_packs_of<Frame::Body>(chain, job, first, last, b);
      break;
    case Frame::Hybrid:
      evaluate_packs_of<Frame::Hybrid>(chain, job, first, last, b);
      break;
  }
}
