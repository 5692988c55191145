// diffkin::jacobian: the exact relations between the three Jacobians (spec/CONVENTIONS.md §4).
#pragma once

#include "se3.hpp"

namespace diffkin {
namespace jacobian {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Jb = Ad_{T^-1} Js, for J_space in order (omega, v) and the end-effector pose T_w_e.
inline Matrix6Xd space_to_body(const Matrix6Xd& J_space, const Eigen::Matrix4d& T_w_e) {
  return se3::adjoint(se3::inverse(T_w_e)) * J_space;
}

/// Jh = [[I, 0], [-[p], I]] Js: the reference point moves from the world origin to p.
inline Matrix6Xd space_to_hybrid(const Matrix6Xd& J_space, const Eigen::Vector3d& p) {
  Matrix6Xd J_hybrid = J_space;
  J_hybrid.middleRows<3>(LINEAR) -= so3::hat(p) * J_space.middleRows<3>(ANGULAR);
  return J_hybrid;
}

/// Jh = blkdiag(R, R) Jb, R the end-effector orientation R_w_e.
inline Matrix6Xd body_to_hybrid(const Matrix6Xd& J_body, const Eigen::Matrix3d& R_w_e) {
  Matrix6Xd J_hybrid(6, J_body.cols());
  J_hybrid.middleRows<3>(ANGULAR) = R_w_e * J_body.middleRows<3>(ANGULAR);
  J_hybrid.middleRows<3>(LINEAR) = R_w_e * J_body.middleRows<3>(LINEAR);
  return J_hybrid;
}

/// The same Jacobian with its halves swapped: (omega, v) <-> (v, omega).
inline Matrix6Xd swap_halves(const Matrix6Xd& J) {
  Matrix6Xd out(6, J.cols());
  out.topRows<3>() = J.bottomRows<3>();
  out.bottomRows<3>() = J.topRows<3>();
  return out;
}

}  // namespace jacobian
}  // namespace diffkin
