// diffkin's core alone (diffkin::core, <diffkin/core.hpp>): the lesson's planar 2R from its
// screws, its space and hybrid Jacobians checked against their closed forms
// (docs/errata.md §1: l1 = 1, l2 = 0.8, q = (0.5, -0.3)). Exit status 1 if one differs.
#include <diffkin/core.hpp>
#include <cmath>
#include <iostream>

int main() {
  const double l1 = 1.0, l2 = 0.8, q1 = 0.5, q2 = -0.3;
  diffkin::Screws S(2, 6);
  S << 0, 0, 1, 0, 0, 0,    // joint 1 on the base z axis
      0, 0, 1, 0, -l1, 0;  // joint 2 on the z axis through (l1, 0, 0): v = -omega x p
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M(0, 3) = l1 + l2;
  const diffkin::Robot robot = diffkin::Robot::from_poe(S, M, diffkin::PoeForm::Space);

  diffkin::Workspace ws(robot);
  const Eigen::Vector2d q(q1, q2);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_space(6, 2), J_hybrid(6, 2);
  robot.jacobian(q, diffkin::Frame::Space, ws, J_space);
  robot.jacobian(q, diffkin::Frame::Hybrid, ws, J_hybrid);

  // Rows (omega, v). Space: joint 2's axis through (l1 c1, l1 s1) gives v = (l1 s1, -l1 c1).
  // Hybrid: the velocity of the end-effector origin, z x (p - o_j).
  const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
  Eigen::Matrix<double, 6, 2> J_space_expected, J_hybrid_expected;
  J_space_expected << 0, 0, 0, 0, 1, 1, 0, l1 * s1, 0, -l1 * c1, 0, 0;
  J_hybrid_expected << 0, 0, 0, 0, 1, 1, -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12, 0, 0;

  const double space_error = (J_space - J_space_expected).cwiseAbs().maxCoeff();
  const double hybrid_error = (J_hybrid - J_hybrid_expected).cwiseAbs().maxCoeff();
  std::cout << "J_hybrid =\n"
            << J_hybrid << "\n\nlargest difference from the closed form: space " << space_error << ", hybrid "
            << hybrid_error << "\n";
  return space_error < 1e-12 && hybrid_error < 1e-12 ? 0 : 1;
}
