// Test support: random robots, finite differences of FK on SE(3), vector-file reading.
#pragma once

#include <diffkin/diffkin.hpp>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace diffkin::test {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

inline Eigen::Matrix4d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Quaterniond rotation(normal(rng), normal(rng), normal(rng), normal(rng));
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation.normalized().toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.5;
  return T;
}

inline Robot random_dh_robot(std::mt19937& rng, int n, DHConvention convention) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(-0.5, 0.5);
  std::vector<DHJoint> joints(n);
  for (DHJoint& joint : joints) {
    joint.type = rng() % 4 == 0 ? JointType::Prismatic : JointType::Revolute;
    joint = {joint.type, length(rng), angle(rng), length(rng), angle(rng)};
  }
  return Robot::from_dh(joints, convention, random_pose(rng), random_pose(rng));
}

inline Robot random_poe_robot(std::mt19937& rng, int n, PoeForm form) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Screws screws(n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Vector3d r(normal(rng), normal(rng), normal(rng));
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0) {
      screws.row(i) << 0, 0, 0, w.x(), w.y(), w.z();  // prismatic
    } else {
      const double pitch = kind == 1 ? 0.3 * normal(rng) : 0.0;
      const Eigen::Vector3d v = -w.cross(r) + pitch * w;
      screws.row(i) << w.x(), w.y(), w.z(), v.x(), v.y(), v.z();
    }
  }
  return Robot::from_poe(screws, random_pose(rng), form, random_pose(rng), random_pose(rng));
}

inline Eigen::VectorXd random_q(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = angle(rng);
  return q;
}

inline Matrix6Xd jacobian(const Robot& robot, const Eigen::VectorXd& q, Frame frame, Order order = Order::WV) {
  Workspace ws(robot);
  Matrix6Xd J(6, robot.dof());
  robot.jacobian(q, frame, ws, J, order);
  return J;
}

inline Eigen::Matrix4d fk(const Robot& robot, const Eigen::VectorXd& q) {
  Workspace ws(robot);
  return robot.fk(q, ws);
}

/// Central differences on SE(3) of a pose T(q) along each joint: log(T(q+h e_i) T(q-h e_i)^-1)/2h
/// (space), log(T(q-h e_i)^-1 T(q+h e_i))/2h (body); hybrid from the space angular part and
/// the difference of positions.
template <class PoseOf>
Matrix6Xd finite_difference_of(const PoseOf& pose_of, const Eigen::VectorXd& q, Frame frame, double h = 1e-6) {
  Matrix6Xd J(6, q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Matrix4d Tp = pose_of(qp), Tm = pose_of(qm);
    const Vector6d V_space = se3::log(Tp * se3::inverse(Tm)) / (2 * h);
    const Vector6d V_body = se3::log(se3::inverse(Tm) * Tp) / (2 * h);
    if (frame == Frame::Space) {
      J.col(i) = V_space;
    } else if (frame == Frame::Body) {
      J.col(i) = V_body;
    } else {
      J.col(i) << V_space.segment<3>(ANGULAR), (Tp - Tm).topRightCorner<3, 1>() / (2 * h);
    }
  }
  return J;
}

/// finite_difference_of the end-effector pose fk(q).
inline Matrix6Xd finite_difference(const Robot& robot, const Eigen::VectorXd& q, Frame frame, double h = 1e-6) {
  return finite_difference_of([&robot](const Eigen::VectorXd& x) { return fk(robot, x); }, q, frame, h);
}

inline nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return nlohmann::json::parse(text.str());
}

inline Eigen::MatrixXd matrix_from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd M(rows.size(), rows.at(0).size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) M(r, c) = rows[r][c].get<double>();
  }
  return M;
}

inline void expect_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, double tol,
                        const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  const double err = (actual - expected).cwiseAbs().maxCoeff();
  EXPECT_LE(err, tol) << what << "\nactual:\n" << actual << "\nexpected:\n" << expected;
}

}  // namespace diffkin::test
