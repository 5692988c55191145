// diffkin::analysis: the peer vectors of spec/vectors/analysis, finite differences, closed
// forms of known singularities, check() catching wrong Jacobians, equivalent(), input
// errors, and the allocation-free hot paths.
#include <atomic>
#include <complex>
#include <cstdlib>
#include <new>

#include "support.hpp"

// Counts every heap allocation of this test program (diffkin_alloc_test does the same for
// fk and jacobian); only the AllocationFree test reads the counter.
namespace {
std::atomic<long> analysis_allocations{0};
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++analysis_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace diffkin::test {
namespace {

namespace an = diffkin::analysis;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr Frame kFrames[] = {Frame::Space, Frame::Body, Frame::Hybrid};
constexpr an::Measure kMeasures[] = {an::Measure::Yoshikawa, an::Measure::Condition, an::Measure::InverseCondition,
                                     an::Measure::MinSingularValue, an::Measure::Isotropy};
constexpr an::Representation kRepresentations[] = {an::Representation::RPY, an::Representation::ZYX,
                                                   an::Representation::ExponentialCoordinates,
                                                   an::Representation::Quaternion};
const char* frame_name(Frame f) { return an::to_string(f); }

VectorXd vector_from_json(const nlohmann::json& values) {
  VectorXd v(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) v[i] = values[i].get<double>();
  return v;
}

/// An (n, 6, n) JSON tensor H[k] as the 6 x n^2 layout of an::hessian.
Matrix6Xd hessian_from_json(const nlohmann::json& H) {
  const Eigen::Index n = static_cast<Eigen::Index>(H.size());
  Matrix6Xd out(6, n * n);
  for (Eigen::Index k = 0; k < n; ++k) out.middleCols(k * n, n) = matrix_from_json(H[k]);
  return out;
}

nlohmann::json vector_file(const std::string& stem) {
  return read_json_file(std::string(DIFFKIN_SPEC_DIR) + "/vectors/analysis/" + stem + ".json");
}

template <class F>
void for_each_case(const std::string& stem, F&& f) {
  const nlohmann::json file = vector_file(stem);
  ASSERT_EQ(file.at("schema").get<std::string>(), "diffkin-analysis-vectors/1");
  const double tol = file.at("tolerance").at("abs").get<double>();
  int count = 0;
  for (const auto& group : file.at("groups")) {
    const Robot robot = from_json(group.at("model"), stem);
    for (const auto& c : group.at("cases")) {
      f(robot, c, tol, c.at("id").get<std::string>());
      ++count;
    }
  }
  EXPECT_EQ(count, file.at("number_of_cases").get<int>());
  EXPECT_GT(count, 20);
}

std::vector<Robot> random_robots(std::mt19937& rng) {
  std::vector<Robot> robots;
  for (int n : {1, 2, 6, 7}) {
    robots.push_back(random_dh_robot(rng, n, DHConvention::Standard));
    robots.push_back(random_dh_robot(rng, n, DHConvention::Modified));
    robots.push_back(random_poe_robot(rng, n, PoeForm::Space));
    robots.push_back(random_poe_robot(rng, n, PoeForm::Body));
  }
  return robots;
}

std::vector<Robot> model_robots() {
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(DIFFKIN_MODELS_DIR)) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<Robot> robots;
  for (const auto& path : paths) robots.push_back(load(path.string()));
  return robots;
}

Robot ur5() {
  const double h = M_PI / 2;
  return Robot::from_dh({{JointType::Revolute, 0.0, h, 0.089159, 0.0},
                         {JointType::Revolute, -0.425, 0.0, 0.0, 0.0},
                         {JointType::Revolute, -0.39225, 0.0, 0.0, 0.0},
                         {JointType::Revolute, 0.0, h, 0.10915, 0.0},
                         {JointType::Revolute, 0.0, -h, 0.09465, 0.0},
                         {JointType::Revolute, 0.0, 0.0, 0.0823, 0.0}},
                        DHConvention::Standard);
}

template <class F>
void expect_error(F&& f, const std::string& code, const std::string& where) {
  try {
    f();
    ADD_FAILURE() << "expected Error(" << code << ")";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

// ----------------------------------------------------------------------------------------
// Vectors

TEST(AnalysisVectors, JacobianDot) {
  for_each_case("jacobian_dot", [](const Robot& robot, const nlohmann::json& c, double tol, const std::string& id) {
    const VectorXd q = vector_from_json(c.at("q")), qdot = vector_from_json(c.at("qdot"));
    for (Frame frame : kFrames) {
      const MatrixXd expected = matrix_from_json(c.at(std::string("Jdot_") + frame_name(frame)));
      expect_near(an::jacobian_dot(robot, q, qdot, frame), expected, tol, id + " " + frame_name(frame));
      expect_near(an::jacobian_dot(robot, q, qdot, frame, Order::VW), jacobian::swap_halves(expected), tol, id + " vw");
    }
  });
}

TEST(AnalysisVectors, Hessian) {
  for_each_case("hessian", [](const Robot& robot, const nlohmann::json& c, double tol, const std::string& id) {
    const VectorXd q = vector_from_json(c.at("q"));
    an::AnalysisWorkspace ws(robot);
    Matrix6Xd H(6, robot.dof() * robot.dof());
    for (Frame frame : kFrames) {
      const Matrix6Xd expected = hessian_from_json(c.at(std::string("H_") + frame_name(frame)));
      an::hessian(robot, q, frame, ws, H);
      expect_near(H, expected, tol, id + " " + frame_name(frame));
      const std::vector<Matrix6Xd> blocks = an::hessian(robot, q, frame);
      for (int k = 0; k < robot.dof(); ++k) {
        expect_near(blocks[k], expected.middleCols(k * robot.dof(), robot.dof()), tol, id + " block");
      }
    }
  });
}

an::Task task_of(const nlohmann::json& task) {
  an::Rows rows;
  const nlohmann::json& part = task.at("part");
  if (part.is_string()) {
    const std::string name = part.get<std::string>();
    rows = an::rows_of(name == "translational" ? an::Part::Translational
                       : name == "rotational"  ? an::Part::Rotational
                                               : an::Part::Full);
  } else {
    for (const auto& r : part) rows.set(r.get<int>());
  }
  return an::Task(rows, Frame::Hybrid, task.at("length").is_null() ? 1.0 : task.at("length").get<double>());
}

TEST(AnalysisVectors, Manipulability) {
  for_each_case("manipulability", [](const Robot& robot, const nlohmann::json& c, double tol, const std::string& id) {
    const VectorXd q = vector_from_json(c.at("q"));
    an::AnalysisWorkspace ws(robot);
    const an::SingularityReport report = an::singularities(robot, q);
    EXPECT_EQ(report.rank, c.at("rank").get<int>()) << id;
    for (const auto& task_json : c.at("tasks")) {
      const an::Task task = task_of(task_json);
      for (an::Measure measure : kMeasures) {
        const double value = an::manipulability(robot, q, measure, task, ws);
        const nlohmann::json& expected = task_json.at("measures").at(an::to_string(measure));
        if (expected.is_null()) {
          EXPECT_TRUE(measure == an::Measure::Condition ? value > 1e12 : value < 1e-4) << id << " " << value;
        } else {
          EXPECT_NEAR(value, expected.get<double>(), tol) << id << " " << an::to_string(measure);
        }
        Matrix6Xd J(6, robot.dof());
        robot.jacobian(q, Frame::Hybrid, ws.kinematics, J);
        EXPECT_EQ(an::manipulability(J, measure, task), value) << id;
      }
      const VectorXd singular_values = vector_from_json(task_json.at("singular_values"));
      Matrix6Xd J(6, robot.dof());
      robot.jacobian(q, Frame::Hybrid, ws.kinematics, J);
      expect_near(an::ellipsoid(J, an::EllipsoidKind::Velocity, task).singular_values.head(singular_values.size()),
                  singular_values, tol, id + " singular values");
      if (task_json.contains("yoshikawa_gradient")) {
        expect_near(an::manipulability_gradient(robot, q, an::Measure::Yoshikawa, task),
                    vector_from_json(task_json.at("yoshikawa_gradient")), tol, id + " gradient");
      }
    }
  });
}

TEST(AnalysisVectors, AnalyticJacobian) {
  for_each_case("analytic_jacobian",
                [](const Robot& robot, const nlohmann::json& c, double tol, const std::string& id) {
                  const VectorXd q = vector_from_json(c.at("q"));
                  for (an::Representation representation : kRepresentations) {
                    const std::string name = an::to_string(representation);
                    if (c.contains("expected_error") && c.at("expected_error").contains(name)) {
                      expect_error([&] { an::analytic_jacobian(robot, q, representation); },
                                   c.at("expected_error").at(name).get<std::string>(), "q = [");
                      continue;
                    }
                    const MatrixXd expected = matrix_from_json(c.at("J_" + name));
                    expect_near(an::analytic_jacobian(robot, q, representation), expected, tol, id + " " + name);
                    const int m = an::coordinate_count(representation);
                    MatrixXd vw(m + 3, robot.dof());
                    vw << expected.bottomRows(3), expected.topRows(m);
                    expect_near(an::analytic_jacobian(robot, q, representation, Order::VW), vw, tol, id + " vw");
                  }
                });
}

// ----------------------------------------------------------------------------------------
// Finite differences

TEST(Analysis, JacobianDotAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(40);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const Robot& robot : random_robots(rng)) {
    const int n = robot.dof();
    an::AnalysisWorkspace ws(robot);
    for (int trial = 0; trial < 3; ++trial) {
      const VectorXd q = random_q(rng, n);
      VectorXd qdot(n);
      for (int k = 0; k < n; ++k) qdot[k] = unit(rng);
      const VectorXd steps = VectorXd::Constant(n, 1e-6);
      for (Frame frame : kFrames) {
        Matrix6Xd Jdot(6, n), H(6, n * n);
        an::jacobian_dot(robot, q, qdot, frame, ws, Jdot);
        an::hessian(robot, q, frame, ws, H);
        expect_near(Jdot, an::finite_difference_jacobian_dot(robot, q, qdot, frame, 1e-6), 1e-6, "jacobian_dot");
        expect_near(H, an::finite_difference_hessian(robot, q, frame, steps), 1e-6, "hessian");
        Matrix6Xd contracted = Matrix6Xd::Zero(6, n);
        for (int k = 0; k < n; ++k) contracted += H.middleCols(k * n, n) * qdot[k];
        expect_near(Jdot, contracted, 1e-12, "sum_k H[k] qdot_k");
      }
    }
  }
}

TEST(Analysis, ManipulabilityGradientsMatchFiniteDifferences) {
  std::mt19937 rng(41);
  int checked = 0;
  for (const Robot& robot : random_robots(rng)) {
    const VectorXd q = random_q(rng, robot.dof());
    for (an::Part part : {an::Part::Translational, an::Part::Rotational, an::Part::Full}) {
      const an::Task task(part, Frame::Hybrid, part == an::Part::Full ? 0.7 : 1.0);
      for (an::Measure measure : kMeasures) {
        VectorXd gradient;
        try {
          gradient = an::manipulability_gradient(robot, q, measure, task);
        } catch (const Error& e) {
          EXPECT_EQ(e.code(), diffkin::errc::not_differentiable);
          continue;
        }
        an::AnalysisWorkspace ws(robot);
        const double h = 1e-6, value = an::manipulability(robot, q, measure, task, ws);
        for (int j = 0; j < robot.dof(); ++j) {
          VectorXd qp = q, qm = q;
          qp[j] += h;
          qm[j] -= h;
          const double fd =
              (an::manipulability(robot, qp, measure, task, ws) - an::manipulability(robot, qm, measure, task, ws)) /
              (2 * h);
          EXPECT_NEAR(gradient[j], fd, 1e-5 * std::max(1.0, std::abs(value)) + 1e-5 * std::abs(fd))
              << an::to_string(measure) << " " << an::to_string(part) << " joint " << j;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

// ----------------------------------------------------------------------------------------
// Known singularities and ellipsoids

TEST(Analysis, Planar2RAtQ2ZeroLosesTheRadialDirection) {
  const Robot arm = load(DIFFKIN_MODELS_DIR "/planar2r.json");
  const double q1 = 0.7, l1 = 1.0, l2 = 0.8;
  an::Rows xy;
  xy.set(LINEAR).set(LINEAR + 1);
  const an::SingularityReport report = an::singularities(arm, Eigen::Vector2d(q1, 0.0), an::Task(xy));
  EXPECT_TRUE(report.singular);
  EXPECT_EQ(report.rank, 1);
  Vector6d radial = Vector6d::Zero();
  radial[LINEAR] = std::cos(q1);
  radial[LINEAR + 1] = std::sin(q1);
  expect_near(report.lost_directions, radial, 1e-12, "lost direction");
  const Eigen::Vector2d null = Eigen::Vector2d(l2, -(l1 + l2)).normalized();
  EXPECT_NEAR(std::abs(report.null_directions.col(0).dot(null)), 1.0, 1e-12);
  EXPECT_EQ(report.joints_involved, (std::vector<int>{0, 1}));
  EXPECT_FALSE(an::singularities(arm, Eigen::Vector2d(q1, 0.4), an::Task(xy)).singular);
  EXPECT_NEAR(
      an::measure(test::jacobian(arm, Eigen::Vector2d(q1, 0.4), Frame::Hybrid)(std::vector<int>{3, 4}, Eigen::all),
                  an::Measure::Yoshikawa),
      l1 * l2 * std::sin(0.4), 1e-15);
}

TEST(Analysis, PumaWristSingularity) {
  const Robot puma = load(DIFFKIN_MODELS_DIR "/puma560.json");
  VectorXd q(6);
  q << 0.4, -0.9, 0.6, 1.1, 0.0, -0.5;
  const an::SingularityReport report = an::singularities(puma, q);
  EXPECT_TRUE(report.singular);
  EXPECT_EQ(report.rank, 5);
  Vector6d null;
  null << 0, 0, 0, 1, 0, -1;
  expect_near(report.null_directions, null.normalized(), 1e-12, "null direction");
  EXPECT_EQ(report.joints_involved, (std::vector<int>{3, 5}));
  const Matrix6Xd J = jacobian(puma, q, Frame::Hybrid);
  EXPECT_LT((report.lost_directions.transpose() * J).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Analysis, Ur5WristElbowAndShoulderSingularities) {
  const Robot arm = ur5();
  const double a2 = -0.425, a3 = -0.39225, d5 = 0.09465;
  auto det = [&](const VectorXd& q) {
    return -a2 * a3 * std::sin(q[2]) * std::sin(q[4]) *
           (a2 * std::cos(q[1]) + a3 * std::cos(q[1] + q[2]) + d5 * std::sin(q[1] + q[2] + q[3]));
  };
  const double q3 = 1.0, c = 0.05;
  const std::complex<double> z = a2 + a3 * std::polar(1.0, q3);
  const double q2 = std::acos(c / std::abs(z)) - std::arg(z);
  VectorXd wrist(6), elbow(6), shoulder(6);
  wrist << 0.3, -1.1, 1.4, -0.6, 0.0, 0.8;
  elbow << 0.3, -1.1, 0.0, -0.6, 0.9, 0.8;
  shoulder << 0.4, q2, q3, std::asin(-c / d5) - q2 - q3, 0.9, -0.7;
  const std::pair<VectorXd, std::vector<int>> cases[] = {{wrist, {1, 2, 3, 5}}, {elbow, {1, 2, 3}}, {shoulder, {}}};
  for (const auto& [q, joints] : cases) {
    EXPECT_NEAR(det(q), 0.0, 1e-15);
    const an::SingularityReport report = an::singularities(arm, q);
    EXPECT_TRUE(report.singular);
    EXPECT_EQ(report.rank, 5);
    if (!joints.empty()) {
      EXPECT_EQ(report.joints_involved, joints);
    }
    VectorXd nearby = q;
    nearby.segment(1, 4).array() += 0.05;
    EXPECT_FALSE(an::singularities(arm, nearby).singular);
    EXPECT_NEAR(jacobian(arm, nearby, Frame::Hybrid).determinant(), det(nearby), 1e-12);
  }
}

TEST(Analysis, EllipsoidAxesAreTheSingularVectors) {
  std::mt19937 rng(42);
  for (const Robot& robot : random_robots(rng)) {
    const VectorXd q = random_q(rng, robot.dof());
    const Matrix6Xd J = jacobian(robot, q, Frame::Hybrid);
    for (an::Part part : {an::Part::Translational, an::Part::Rotational, an::Part::Full}) {
      const an::Ellipsoid velocity = an::ellipsoid(J, an::EllipsoidKind::Velocity, part);
      const an::Ellipsoid force = an::ellipsoid(J, an::EllipsoidKind::Force, part);
      const Eigen::Index k = velocity.axes.rows();
      MatrixXd A(k, robot.dof());
      for (Eigen::Index t = 0, r = 0; r < 6; ++r) {
        if (an::rows_of(part).test(r)) A.row(t++) = J.row(r);
      }
      const Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeFullU);
      expect_near(velocity.axes.transpose() * velocity.axes, MatrixXd::Identity(k, k), 1e-12, "orthonormal axes");
      const Eigen::Index p = svd.singularValues().size();
      expect_near(velocity.lengths.head(p), svd.singularValues(), 1e-9, "lengths");
      for (Eigen::Index i = 0; i < p; ++i) {
        const double s = svd.singularValues()[i];
        if (s > 1e-9) {
          EXPECT_NEAR(force.lengths[i], 1.0 / s, 1e-9 / s);
          expect_near(A * A.transpose() * velocity.axes.col(i), s * s * velocity.axes.col(i), 1e-9, "A A^T u = s^2 u");
        }
      }
    }
  }
}

// ----------------------------------------------------------------------------------------
// Analytic Jacobians

TEST(Analysis, AnalyticJacobiansMatchFiniteDifferencesOfTheRepresentation) {
  std::mt19937 rng(43);
  for (const Robot& robot : random_robots(rng)) {
    const VectorXd q = random_q(rng, robot.dof());
    const Eigen::Matrix3d R = fk(robot, q).topLeftCorner<3, 3>();
    for (an::Representation representation : kRepresentations) {
      if (an::representation_margin(R, representation) < 1e-3) continue;
      const MatrixXd J_a = an::analytic_jacobian(robot, q, representation);
      const int m = an::coordinate_count(representation);
      const double h = 1e-6;
      for (int i = 0; i < robot.dof(); ++i) {
        VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Matrix4d Tp = fk(robot, qp), Tm = fk(robot, qm);
        VectorXd phi_p = an::orientation_coordinates(Tp.topLeftCorner<3, 3>(), representation);
        VectorXd phi_m = an::orientation_coordinates(Tm.topLeftCorner<3, 3>(), representation);
        if (representation == an::Representation::RPY || representation == an::Representation::ZYX) {
          for (int c = 0; c < 3; ++c) phi_m[c] = phi_p[c] - std::remainder(phi_p[c] - phi_m[c], 2 * M_PI);
        }
        if (representation == an::Representation::Quaternion && phi_p.dot(phi_m) < 0) phi_m = -phi_m;
        expect_near(J_a.col(i).head(m), (phi_p - phi_m) / (2 * h), 2e-5,
                    std::string("phi ") + an::to_string(representation));
        expect_near(J_a.col(i).tail(3), (Tp - Tm).topRightCorner<3, 1>() / (2 * h), 1e-6, "p");
      }
    }
  }
}

TEST(Analysis, RepresentationSingularitiesAreErrors) {
  Screws about_y(1, 6), about_z(1, 6);
  about_y << 0, 1, 0, 0, 0, 0;
  about_z << 0, 0, 1, 0, 0, 0;
  const Robot pitch = Robot::from_poe(about_y, Eigen::Matrix4d::Identity(), PoeForm::Space);
  const Robot yaw = Robot::from_poe(about_z, Eigen::Matrix4d::Identity(), PoeForm::Space);
  for (double angle : {M_PI / 2, -M_PI / 2}) {
    for (an::Representation r : {an::Representation::RPY, an::Representation::ZYX}) {
      expect_error([&] { an::analytic_jacobian(pitch, VectorXd::Constant(1, angle), r); },
                   diffkin::errc::representation_singular, "pitch");
    }
    EXPECT_TRUE(an::analytic_jacobian(pitch, VectorXd::Constant(1, angle), an::Representation::Quaternion).allFinite());
  }
  expect_error(
      [&] { an::analytic_jacobian(yaw, VectorXd::Constant(1, M_PI), an::Representation::ExponentialCoordinates); },
      diffkin::errc::representation_singular, "not unique");
  EXPECT_EQ(an::representation_margin(Eigen::Matrix3d::Identity(), an::Representation::Quaternion),
            std::numeric_limits<double>::infinity());
  const MatrixXd near = an::analytic_jacobian(pitch, VectorXd::Constant(1, M_PI / 2 - 1e-6), an::Representation::ZYX);
  EXPECT_NEAR(near(1, 0), 1.0, 1e-12);
}

// ----------------------------------------------------------------------------------------
// check and equivalent

TEST(Analysis, CheckPassesOnEveryModelAndRandomRobot) {
  std::mt19937 rng(44);
  std::vector<Robot> robots = model_robots();
  EXPECT_GE(robots.size(), 4u);
  for (const Robot& robot : random_robots(rng)) robots.push_back(robot);
  for (const Robot& robot : robots) {
    for (std::uint64_t seed : {0u, 1u}) {
      const VectorXd q = an::random_configuration(robot, seed);
      an::CheckOptions options;
      options.seed = seed;
      const an::CheckReport report = an::check(robot, q, options);
      EXPECT_TRUE(report.passed) << robot.name() << "\n" << report.to_string();
      EXPECT_FALSE(report.entries.empty());
    }
  }
}

TEST(Analysis, CheckCatchesASpaceJacobianGivenAsHybrid) {
  const Robot puma = load(DIFFKIN_MODELS_DIR "/puma560.json");
  VectorXd q(6);
  q << 0.1, -0.5, 0.8, 0.3, 0.6, -0.2;
  an::CheckOptions options;
  options.jacobian = [&](const VectorXd& x) { return jacobian(puma, x, Frame::Space); };
  options.frame = Frame::Hybrid;
  const an::CheckReport wrong = an::check(puma, q, options);
  EXPECT_FALSE(wrong.passed);
  EXPECT_NE(wrong.to_string().find("FAIL"), std::string::npos);
  options.frame.reset();
  const an::CheckReport identified = an::check(puma, q, options);
  EXPECT_TRUE(identified.passed);
  ASSERT_EQ(identified.matches.size(), 1u);
  EXPECT_EQ(identified.matches[0].first, Frame::Space);
  EXPECT_EQ(identified.matches[0].second, Order::WV);
  options.jacobian = [&](const VectorXd& x) { return jacobian(puma, x, Frame::Hybrid, Order::VW); };
  const an::CheckReport vw = an::check(puma, q, options);
  ASSERT_EQ(vw.matches.size(), 1u);
  EXPECT_EQ(vw.matches[0].second, Order::VW);
  // A hybrid J-dot without its [[0, 0], [-[pdot], 0]] Js term fails.
  an::CheckOptions jdot;
  jdot.frame = Frame::Hybrid;
  jdot.jacobian_dot = [&](const VectorXd& x, const VectorXd& v) {
    Matrix6Xd J = an::jacobian_dot(puma, x, v, Frame::Space);
    return Matrix6Xd(jacobian::space_to_hybrid(J, fk(puma, x).topRightCorner<3, 1>()));
  };
  EXPECT_FALSE(an::check(puma, q, jdot).passed);
  jdot.jacobian_dot = [&](const VectorXd& x, const VectorXd& v) { return an::jacobian_dot(puma, x, v, Frame::Hybrid); };
  EXPECT_TRUE(an::check(puma, q, jdot).passed);
}

TEST(Analysis, EquivalentDescriptions) {
  const Robot puma = load(DIFFKIN_MODELS_DIR "/puma560.json");
  for (PoeForm form : {PoeForm::Space, PoeForm::Body}) {
    const an::EquivalenceReport report = an::equivalent(puma, puma.to_poe(form));
    EXPECT_TRUE(report.equivalent) << report.to_string();
    EXPECT_LT(report.worst_error, 1e-12);
  }
  std::vector<DHJoint> rows = {{JointType::Revolute, 1.0, 0.0, 0.0, 0.0}, {JointType::Revolute, 0.8, 0.0, 0.0, 0.0}};
  const Robot arm = Robot::from_dh(rows, DHConvention::Standard);
  rows[1].a += 1e-3;
  const an::EquivalenceReport perturbed = an::equivalent(arm, Robot::from_dh(rows, DHConvention::Standard));
  EXPECT_FALSE(perturbed.equivalent);
  EXPECT_EQ(perturbed.worst_q.size(), 2);
  EXPECT_FALSE(an::equivalent(arm, puma).equivalent);

  std::mt19937 rng(45);
  const Eigen::Matrix4d base = random_pose(rng), tool = random_pose(rng);
  const Robot poe = puma.to_poe(PoeForm::Space);
  const Robot moved_base = Robot::from_poe(poe.screws(PoeForm::Space), poe.home(), PoeForm::Space, base);
  EXPECT_FALSE(an::equivalent(puma, moved_base).equivalent);
  an::EquivalenceOptions options;
  options.base_offset = true;
  const an::EquivalenceReport with_base = an::equivalent(puma, moved_base, options);
  EXPECT_TRUE(with_base.equivalent) << with_base.to_string();
  expect_near(with_base.base_offset, base, 1e-12, "fitted base offset");
  options.tool_offset = true;
  for (const Robot& robot : {puma, arm}) {
    const Robot p = robot.to_poe(PoeForm::Space);
    const Robot moved = Robot::from_poe(p.screws(PoeForm::Space), p.home(), PoeForm::Space, base, tool);
    const an::EquivalenceReport both = an::equivalent(robot, moved, options);
    EXPECT_TRUE(both.equivalent) << both.to_string();
  }
}

// ----------------------------------------------------------------------------------------
// Errors and allocations

TEST(Analysis, BadInputRaisesStableCodes) {
  const Robot puma = load(DIFFKIN_MODELS_DIR "/puma560.json");
  const VectorXd q = VectorXd::Zero(6);
  an::AnalysisWorkspace ws(puma);
  Matrix6Xd out(6, 6), small(6, 5);
  expect_error([&] { an::jacobian_dot(puma, q, VectorXd::Zero(5), Frame::Space, ws, out); }, diffkin::errc::q_shape,
               "qdot");
  expect_error([&] { an::jacobian_dot(puma, VectorXd::Zero(5), q, Frame::Space, ws, out); }, diffkin::errc::q_shape,
               "q:");
  expect_error([&] { an::jacobian_dot(puma, q, q, Frame::Space, ws, small); }, diffkin::errc::wrong_shape, "output");
  VectorXd bad = q;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { an::hessian(puma, bad, Frame::Body, ws, ws.H); }, diffkin::errc::non_finite, "q[3]");
  expect_error(
      [&] { an::manipulability(jacobian(puma, q, Frame::Hybrid), an::Measure::Yoshikawa, an::Part::Full, -1.0); },
      diffkin::errc::out_of_range, "length");
  expect_error([&] { an::manipulability(puma, q, an::Measure::Yoshikawa, an::Task(an::Rows()), ws); },
               diffkin::errc::unknown_part, "part");
  VectorXd wrist(6);
  wrist << 0.4, -0.9, 0.6, 1.1, 0.0, -0.5;
  expect_error([&] { an::manipulability_gradient(puma, wrist, an::Measure::Condition, an::Part::Full); },
               diffkin::errc::not_differentiable, "singular");
  expect_error([&] { an::singularities(puma, q, an::Part::Full, 0.0); }, diffkin::errc::out_of_range, "tolerance");
  an::CheckOptions user;
  user.jacobian = [](const VectorXd&) { return Matrix6Xd::Zero(6, 4); };
  expect_error([&] { an::check(puma, q, user); }, diffkin::errc::wrong_shape, "jacobian(q)");
  an::EquivalenceOptions none;
  none.samples = 0;
  expect_error([&] { an::equivalent(puma, puma, none); }, diffkin::errc::out_of_range, "samples");
}

TEST(Analysis, AllocationFree) {
  std::mt19937 rng(46);
  for (const Robot& robot :
       {random_dh_robot(rng, 6, DHConvention::Standard), random_poe_robot(rng, 7, PoeForm::Body)}) {
    const int n = robot.dof();
    an::AnalysisWorkspace ws(robot);
    Workspace kin(robot);
    const VectorXd q = random_q(rng, n), qdot = random_q(rng, n);
    Matrix6Xd Jdot(6, n), H(6, n * n);
    Eigen::MatrixXd J_a(7, n);
    VectorXd gradient(n);
    double sink = 0.0;
    const long before = analysis_allocations.load();
    for (int k = 0; k < 20; ++k) {
      for (Frame frame : kFrames) {
        an::jacobian_dot(robot, q, qdot, frame, ws, Jdot, k % 2 ? Order::VW : Order::WV);
        an::hessian(robot, q, frame, ws, H);
        sink += Jdot(0, 0) + H(1, 1);
      }
      for (an::Measure measure : kMeasures) {
        sink += an::manipulability(robot, q, measure, an::Part::Full, ws);
        an::manipulability_gradient(robot, q, measure, an::Task(an::Part::Translational), ws, gradient);
        sink += gradient[0];
      }
      an::analytic_jacobian(robot, q, an::Representation::Quaternion, kin, J_a);
      sink += J_a(0, 0);
    }
    EXPECT_EQ(analysis_allocations.load() - before, 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace diffkin::test
