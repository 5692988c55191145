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
  b.T_w_e = forward(chain, b.value.data(), b.sin.data(), b.cos.data(), b.axes.data(), b.origins.data());
  if (!frame) return;
  for (int i = 0; i < n; ++i) {
    double* w = b.columns.data() + 6 * i;
    column(chain, i, *frame, &b.axes[3 * i], &b.origins[3 * i], b.T_w_e, w, w + 3);
  }
}

/// kLanes configurations from k0 on, their results written in place or, where the
/// streams are given, to them.
template <Frame kFrame>
DIFFKIN_KERNEL_INLINE void evaluate_pack(const Chain& chain, const BatchJob& job, std::size_t k0, LineStream* J_stream,
                                         LineStream* T_stream, BatchBuffers& b) {
  const int n = chain.dof, m = chain.size();
  Pack* const value = reinterpret_cast<Pack*>(b.value.get());
  Pack* const sines = reinterpret_cast<Pack*>(b.sin.get());
  Pack* const cosines = reinterpret_cast<Pack*>(b.cos.get());
  Pack* const axes = reinterpret_cast<Pack*>(b.axes.get());
  Pack* const origins = reinterpret_cast<Pack*>(b.origins.get());
  gather_lanes(job.Q + k0 * n, n, b.q_rows.get());
  Pack widest = 0.0;
  for (int i = 0; i < m; ++i) {
    const Pack q = load_pack(b.q_rows.get() + chain.variable[i] * kLanes);
    value[i] = q;
    if (chain.has_mimic) value[i] = chain.multiplier[i] * q + chain.offset[i];
    if (chain.kind[i] == Chain::Prismatic) continue;
    const Pack angle = value[i] + chain.batch_link[i].theta0;
    sincos(angle, sines[i], cosines[i]);
    widest = max_of(widest, abs_of(angle));
  }
  if (any_above(widest, kSincosRange)) {
    for (int i = 0; i < m; ++i) {
      if (chain.kind[i] == Chain::Prismatic) continue;
      for (int l = 0; l < kLanes; ++l) {
        const double angle = lane(value[i], l) + chain.batch_link[i].theta0;
        if (std::abs(angle) <= kSincosRange) continue;
        set_lane(sines[i], l, std::sin(angle));
        set_lane(cosines[i], l, std::cos(angle));
      }
    }
  }
  const Pose<Pack> E = forward(chain, value, sines, cosines, axes, origins);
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

/// The packs first .. last (configurations kLanes first on), in frame kFrame; the loop is
/// here, and the pack inlined, so that what the packs share is read once. With job.stream,
/// the results go out through b.stage and non-temporal stores (LineStream).
template <Frame kFrame>
void evaluate_packs(const Chain& chain, const BatchJob& job, std::size_t first, std::size_t last, BatchBuffers& b) {
  const std::size_t k0 = first * kLanes;
  LineStream* J_stream = nullptr;
  LineStream* T_stream = nullptr;
  alignas(LineStream) unsigned char J_place[sizeof(LineStream)], T_place[sizeof(LineStream)];
  if (kStreams && job.stream && job.J) J_stream = new (J_place) LineStream(job.J + std::size_t(6 * chain.dof) * k0);
  if (kStreams && job.stream && job.T) T_stream = new (T_place) LineStream(job.T + 16 * k0);
  for (std::size_t pack = first; pack < last; ++pack) {
    evaluate_pack<kFrame>(chain, job, pack * kLanes, J_stream, T_stream, b);
  }
  if (J_stream) J_stream->finish();
  if (T_stream) T_stream->finish();
}

/// evaluate_packs in the given frame.
inline void evaluate_batch(const Chain& chain, Frame frame, const BatchJob& job, std::size_t first, std::size_t last,
                           BatchBuffers& b) {
  switch (frame) {
    case Frame::Space: evaluate_packs<Frame::Space>(chain, job, first, last, b); break;
    case Frame::Body: evaluate_packs<Frame::Body>(chain, job, first, last, b); break;
    case Frame::Hybrid: evaluate_packs<Frame::Hybrid>(chain, job, first, last, b); break;
  }
}
