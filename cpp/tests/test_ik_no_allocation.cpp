// ik::solve and ik::joint_rates allocate nothing per call once their workspace and result
// exist: a counting global operator new around them.
#include <diffkin/ik.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "support.hpp"

namespace {
std::atomic<long> allocations{0};
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace diffkin::test {
namespace {

TEST(IkNoAllocation, SolveAndJointRates) {
  const Robot panda = load(std::string(DIFFKIN_SPEC_DIR) + "/vectors/urdf/panda.urdf", "panda_link0", "panda_link8");
  ik::IkWorkspace ws(panda);
  ik::IkResult result;
  result.q.resize(panda.dof());
  ik::IkOptions options;
  options.limits = Eigen::MatrixXd::Constant(7, 2, 2.5);
  options.limits.col(0) *= -1.0;
  options.limits(3, 1) = -0.1;
  const Eigen::VectorXd q0 = ik::nominal_configuration(panda);
  const Eigen::VectorXd q_goal = (Eigen::VectorXd(7) << 0.3, -0.4, 0.2, -2.0, 0.1, 1.5, 0.6).finished();
  Workspace kinematics(panda);
  const Eigen::Matrix4d T_target = panda.fk(q_goal, kinematics);
  Eigen::Matrix4d T_far = T_target;
  T_far(0, 3) += 3.0;  // unreachable: every restart runs
  Eigen::VectorXd qdot(7);
  ik::RateOptions rates;
  rates.secondary = ik::Secondary::Manipulability;
  rates.velocity_limits = Eigen::VectorXd::Constant(7, 1.0);
  rates.joint_weights = Eigen::VectorXd::Constant(7, 2.0);
  ik::RateOptions centring;
  centring.secondary = ik::Secondary::Centering;
  ik::RateOptions user;
  user.secondary = ik::Secondary::Gradient;
  user.gradient = [](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> g) { g = q; };
  const Vector6d V = (Vector6d() << 0.1, 0.0, -0.1, 0.2, 0.1, 0.0).finished();
  ik::IkOptions few = options;
  few.max_restarts = 3;
  const long before = allocations.load();
  ik::solve(panda, T_target, q0, options, ws, result);
  const bool converged = result.converged;
  ik::solve(panda, T_far, q0, few, ws, result);
  ik::joint_rates(panda, q0, V, rates, ws, qdot);
  ik::joint_rates(panda, q0, V, centring, ws, qdot);
  ik::joint_rates(panda, q0, V, user, ws, qdot);
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_TRUE(converged);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.iterations, 4);
  EXPECT_TRUE(qdot.allFinite());
}

TEST(IkNoAllocation, CounterCounts) {
  const long before = allocations.load();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(allocations.load() - before, 1);
}

}  // namespace
}  // namespace diffkin::test
