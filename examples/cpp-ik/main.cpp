// diffkin::ik from C++: a resolved-rate step of the Panda with joint centring in the null
// space, one inverse-kinematics solve and a batch. Built and run by `make test-ik-cpp`
// (cpp/tests/ik), which checks its exit status; docs/ik.md shows its parts.
//
//   ik_example spec/vectors/urdf/panda.urdf
#include <diffkin/ik.hpp>
#include <diffkin/io.hpp>

#include <iostream>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: ik_example PANDA_URDF\n";
    return 2;
  }
  const diffkin::Robot panda = diffkin::load(argv[1], "panda_link0", "panda_link8");
  diffkin::ik::IkWorkspace ws(panda);  // one per thread; the calls below allocate nothing
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.3, 2.5, -2.0, 0.0, 1.8, 0.8).finished();

  // resolved rates
  diffkin::ik::RateOptions rates;
  rates.frame = diffkin::Frame::Hybrid;                // V = (omega, v of the hand), world axes
  rates.secondary = diffkin::ik::Secondary::Centering;  // away from the limits, in the null space
  rates.velocity_limits = Eigen::VectorXd::Constant(7, 2.0);  // rad/s
  diffkin::Vector6d V;
  V << 0.0, 0.0, 0.0, 0.0, 0.05, 0.0;  // 5 cm/s along y
  Eigen::VectorXd qdot(7);
  const diffkin::ik::RateReport report = diffkin::ik::joint_rates(panda, q, V, rates, ws, qdot);
  std::cout << "qdot = " << qdot.transpose() << " (sigma_min " << report.sigma_min << ", damping " << report.damping
            << ")\n";
  // end resolved rates

  diffkin::Workspace kinematics(panda);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7);
  panda.jacobian(q, diffkin::Frame::Hybrid, kinematics, J);
  if ((J * qdot - V).norm() > 1e-9) {
    std::cerr << "ik_example: the rates do not make the twist\n";
    return 1;
  }

  // inverse kinematics
  const Eigen::VectorXd q_goal = (Eigen::VectorXd(7) << 0.3, -0.4, 0.2, -2.0, 0.1, 1.5, 0.6).finished();
  const Eigen::Matrix4d T_target = panda.fk(q_goal, kinematics);
  diffkin::ik::IkOptions options;                      // body-frame SE(3) error, 1e-6 m and rad
  diffkin::ik::IkResult result;
  diffkin::ik::solve(panda, T_target, diffkin::ik::nominal_configuration(panda), options, ws, result);
  std::cout << (result.converged ? "converged" : "did not converge") << " in " << result.iterations
            << " iterations: position error " << result.position_error << " m, rotation error " << result.rotation_error
            << " rad\n";

  // N targets over all cores: T row-major (N, 4, 4), one start for all.
  std::vector<double> targets(16 * 100);
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd q_i = q_goal + 0.01 * i * Eigen::VectorXd::Ones(7);
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(targets.data() + 16 * i) = panda.fk(q_i, kinematics);
  }
  const Eigen::VectorXd q0 = diffkin::ik::nominal_configuration(panda);
  std::vector<diffkin::ik::IkResult> results(100);
  diffkin::ik::solve_batch(panda, targets.data(), 100, q0.data(), 1, options, results.data());
  // end inverse kinematics

  int converged = 0;
  for (const auto& r : results) converged += r.converged;
  std::cout << converged << " of 100 targets reached\n";
  return result.converged && result.position_error <= 1e-6 && converged == 100 ? 0 : 1;
}
