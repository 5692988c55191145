// The walk of the chain and the Jacobian's columns, for one level of the kernel
// (kernel/levels.hpp includes this file once per level, inside that level's namespace and
// target), written once for a scalar type T that is a double (one configuration) or a Pack
// (one configuration per lane). No include guard: it is meant to be included once per level.

/// out = A * F for a rigid F (column-major 4x4 constants).
template <class T>
DIFFKIN_KERNEL_INLINE void compose(const Pose<T>& A, const Eigen::Matrix4d& F_in, Pose<T>& out) {
  const double* F = F_in.data();
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      out.R[3 * col + row] = A.R[row] * F[4 * col] + A.R[3 + row] * F[4 * col + 1] + A.R[6 + row] * F[4 * col + 2];
    }
  }
  for (int row = 0; row < 3; ++row) {
    out.p[row] = A.p[row] + A.R[row] * F[12] + A.R[3 + row] * F[13] + A.R[6 + row] * F[14];
  }
}

/// Joints walked between two rounds of make_rigid: their rounding leaves R off a rotation by
/// at most 1e-13 (kept rigid, the walk of 100 000 joints is within 1e-9 m of the exact pose).
inline constexpr int kRigidBlock = 1024;

/// R <- R (3 I - R^T R) / 2: R, off a rotation by e, made a rotation to e^2.
template <class T>
DIFFKIN_KERNEL_INLINE void make_rigid(Pose<T>& A) {
  T M[9];  // (3 I - R^T R) / 2, symmetric
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const T dot = A.R[3 * a] * A.R[3 * b] + A.R[3 * a + 1] * A.R[3 * b + 1] + A.R[3 * a + 2] * A.R[3 * b + 2];
      M[3 * b + a] = (a == b ? T(1.5) : T(0.0)) - T(0.5) * dot;
    }
  }
  T R[9];
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      R[3 * col + row] = A.R[row] * M[3 * col] + A.R[3 + row] * M[3 * col + 1] + A.R[6 + row] * M[3 * col + 2];
  }
  for (int k = 0; k < 9; ++k) A.R[k] = R[k];
}

/// The parts of the end-effector pose a caller reads: the rotation (the body Jacobian, the
/// pose), the position (the hybrid and body Jacobians, the pose); the space Jacobian needs
/// neither.
struct Needs {
  bool R = true, p = true;
};

/// The batched walk (plan_batch_walk) for joint values `value`; s and c are the sines and
/// cosines of theta0 + value of the revolute and screw joints. Writes joint i's world axis
/// z_i and a point o_i on it (3 per joint) and returns T_w_e, the parts of it that `needs`
/// names. kJoints: the chain's length where it is known when compiled, else 0.
template <int kJoints, class T>
DIFFKIN_KERNEL_INLINE Pose<T> forward(const Chain& chain, const T* value, const T* s, const T* c, T* axes, T* origins,
                                      Needs needs = {}) {
  Pose<T> A, E;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) A.R[3 * col + row] = chain.batch_start(row, col);
  }
  for (int k = 0; k < 3; ++k) A.p[k] = chain.batch_start(k, 3);
  const BatchLink* links = chain.batch_link.data();
  const int n = kJoints ? kJoints : chain.size();
  // Chains of up to kRigidBlock joints, all but the longest, take the inner loop once.
  for (int first = 0; first < n; first += kRigidBlock) {
    if (first > 0) make_rigid(A);
    const int last = n - first > kRigidBlock ? first + kRigidBlock : n;
    DIFFKIN_KERNEL_UNROLL
    for (int i = first; i < last; ++i) {
      const BatchLink& link = links[i];
      const unsigned steps = link.steps;
      if (steps & BatchLink::kGeneral) {
        compose(A, link.G, E);
        A = E;
      }
      if (steps & BatchLink::kSlideX) {
        for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + link.a * A.R[k];
      }
      if (steps & (BatchLink::kQuarterPlus | BatchLink::kQuarterMinus)) {  // y' = +-z, z' = -+y
        for (int k = 0; k < 3; ++k) {
          const T y = A.R[3 + k], z = A.R[6 + k];
          A.R[3 + k] = steps & BatchLink::kQuarterPlus ? z : -z;
          A.R[6 + k] = steps & BatchLink::kQuarterPlus ? -y : y;
        }
      } else if (steps & BatchLink::kTurnX) {
        for (int k = 0; k < 3; ++k) {
          const T y = A.R[3 + k], z = A.R[6 + k];
          A.R[3 + k] = link.cos_alpha * y + link.sin_alpha * z;
          A.R[6 + k] = link.cos_alpha * z - link.sin_alpha * y;
        }
      }
      for (int k = 0; k < 3; ++k) {
        axes[3 * i + k] = A.R[6 + k];
        origins[3 * i + k] = A.p[k];
      }
      if (steps & (BatchLink::kTurnJoint | BatchLink::kTurnFixed)) {
        const T ci = steps & BatchLink::kTurnJoint ? c[i] : T(link.cos_theta0);
        const T si = steps & BatchLink::kTurnJoint ? s[i] : T(link.sin_theta0);
        for (int k = 0; k < 3; ++k) {
          const T x = A.R[k], y = A.R[3 + k];
          A.R[k] = ci * x + si * y;
          A.R[3 + k] = ci * y - si * x;
        }
      }
      if (steps & BatchLink::kSlideFixed) {
        for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + link.d0 * A.R[6 + k];
      } else if (steps & (BatchLink::kSlideJoint | BatchLink::kSlideScrew)) {
        const T shift = link.d0 + (steps & BatchLink::kSlideJoint ? value[i] : chain.pitch[i] * value[i]);
        for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + shift * A.R[6 + k];
      }
    }
  }
  const double* F = chain.F_end.data();
  if (needs.R) {
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) {
        E.R[3 * col + row] = A.R[row] * F[4 * col] + A.R[3 + row] * F[4 * col + 1] + A.R[6 + row] * F[4 * col + 2];
      }
    }
  }
  if (needs.p) {
    for (int row = 0; row < 3; ++row)
      E.p[row] = A.p[row] + A.R[row] * F[12] + A.R[3 + row] * F[13] + A.R[6 + row] * F[14];
  }
  return E;
}

/// Writes joint i's Jacobian column, angular half w and linear half v, from its axis z and
/// origin o and the end-effector pose E (spec/CONVENTIONS.md §4).
template <class T>
DIFFKIN_KERNEL_INLINE void column(const Chain& chain, int i, Frame frame, const T* z, const T* o, const Pose<T>& E,
                                  T* w, T* v) {
  const unsigned steps = chain.batch_link[i].steps;  // the joint's kind, with the walk's other bits
  if (steps & BatchLink::kSlideJoint) {  // prismatic
    for (int k = 0; k < 3; ++k) {
      w[k] = 0.0;
      v[k] = z[k];
    }
  } else {
    T r[3];  // the reference point minus o: -o (space) or p - o (hybrid, body)
    for (int k = 0; k < 3; ++k) r[k] = frame == Frame::Space ? -o[k] : E.p[k] - o[k];
    v[0] = z[1] * r[2] - z[2] * r[1];
    v[1] = z[2] * r[0] - z[0] * r[2];
    v[2] = z[0] * r[1] - z[1] * r[0];
    for (int k = 0; k < 3; ++k) w[k] = z[k];
    if (steps & BatchLink::kSlideScrew) {
      for (int k = 0; k < 3; ++k) v[k] = v[k] + chain.pitch[i] * z[k];
    }
  }
  if (frame == Frame::Body) {  // body: rotate both halves into end-effector axes, R^T x
    T w_b[3], v_b[3];
    for (int col = 0; col < 3; ++col) {
      w_b[col] = E.R[3 * col] * w[0] + E.R[3 * col + 1] * w[1] + E.R[3 * col + 2] * w[2];
      v_b[col] = E.R[3 * col] * v[0] + E.R[3 * col + 1] * v[1] + E.R[3 * col + 2] * v[2];
    }
    for (int k = 0; k < 3; ++k) {
      w[k] = w_b[k];
      v[k] = v_b[k];
    }
  }
}

#if DIFFKIN_KERNEL_ISA == 3
/// Entry (row, col) of the top three rows of a pack's poses.
DIFFKIN_KERNEL_INLINE Native pose_entry(const Pose<Pack>& E, int row, int col) {
  return col < 3 ? E.R[3 * col + row].v : E.p[row].v;
}
#endif

/// Stores a pack's poses, row-major 4 x 4, lane after lane: lane l's at T + 16 l. With
/// AVX-512 two register transposes, with AVX2 three, and the constant last row.
DIFFKIN_KERNEL_INLINE void store_poses(const Pose<Pack>& E, double* T) {
#if DIFFKIN_KERNEL_ISA == 3
  {
    const __m512d top[8] = {pose_entry(E, 0, 0), pose_entry(E, 0, 1), pose_entry(E, 0, 2), pose_entry(E, 0, 3),
                            pose_entry(E, 1, 0), pose_entry(E, 1, 1), pose_entry(E, 1, 2), pose_entry(E, 1, 3)};
    __m512d lane[8];
    transpose_tile(top, lane);  // rows 0 and 1
    for (int l = 0; l < 8; ++l) _mm512_storeu_pd(T + 16 * l, lane[l]);
    // Row 2, a 4 x 8 transpose: pairs of lanes (l, l + 2) in the two halves of a register.
    const __m512d even_01 = _mm512_unpacklo_pd(pose_entry(E, 2, 0), pose_entry(E, 2, 1)),
                  odd_01 = _mm512_unpackhi_pd(pose_entry(E, 2, 0), pose_entry(E, 2, 1));
    const __m512d even_23 = _mm512_unpacklo_pd(pose_entry(E, 2, 2), pose_entry(E, 2, 3)),
                  odd_23 = _mm512_unpackhi_pd(pose_entry(E, 2, 2), pose_entry(E, 2, 3));
    const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11),
                  second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    const __m512d pairs[4] = {
        _mm512_permutex2var_pd(even_01, first, even_23), _mm512_permutex2var_pd(odd_01, first, odd_23),
        _mm512_permutex2var_pd(even_01, second, even_23), _mm512_permutex2var_pd(odd_01, second, odd_23)};
    for (int k = 0; k < 4; ++k) {  // pairs[k] holds lanes l and l + 2, l = 4 (k / 2) + k % 2
      const int l = 4 * (k / 2) + k % 2;
      _mm512_mask_storeu_pd(T + 16 * l + 8, 0x0f, pairs[k]);
      _mm512_mask_storeu_pd(T + 16 * (l + 2) + 4, 0xf0, pairs[k]);
    }
    const __m256d last_row = _mm256_setr_pd(0.0, 0.0, 0.0, 1.0);
    for (int l = 0; l < 8; ++l) _mm256_storeu_pd(T + 16 * l + 12, last_row);
  }
#elif DIFFKIN_KERNEL_ISA == 2
  const __m256d last_row = _mm256_setr_pd(0.0, 0.0, 0.0, 1.0);
  for (int row = 0; row < 3; ++row) {  // row `row` of each lane: a 4 x 4 transpose
    const __m256d in[4] = {E.R[row].v, E.R[3 + row].v, E.R[6 + row].v, E.p[row].v};
    __m256d lane[4];
    transpose_tile(in, lane);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(T + 16 * l + 4 * row, lane[l]);
  }
  for (int l = 0; l < 4; ++l) _mm256_storeu_pd(T + 16 * l + 12, last_row);
#else
  for (int l = 0; l < kLanes; ++l) {
    Pose<double> one;
    for (int k = 0; k < 9; ++k) one.R[k] = lane(E.R[k], l);
    for (int k = 0; k < 3; ++k) one.p[k] = lane(E.p[k], l);
    store_pose(one, T + 16 * l);
  }
#endif
}
