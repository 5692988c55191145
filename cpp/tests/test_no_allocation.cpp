// The hot path allocates nothing: a counting global operator new around fk and jacobian.
#include <atomic>
#include <cstdlib>
#include <new>

#include "support.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace diffkin::test {
namespace {

TEST(NoAllocation, FkAndJacobian) {
  std::mt19937 rng(30);
  const std::vector<Robot> robots = {random_dh_robot(rng, 6, DHConvention::Standard),
                                     random_dh_robot(rng, 7, DHConvention::Modified),
                                     random_poe_robot(rng, 6, PoeForm::Space)};
  for (const Robot& robot : robots) {
    Workspace ws(robot);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
    const Eigen::VectorXd q = random_q(rng, robot.dof());
    const long before = allocations.load();
    double sink = 0.0;
    for (int k = 0; k < 100; ++k) {
      sink += robot.fk(q, ws)(0, 3);
      for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
        robot.jacobian(q, frame, ws, J, k % 2 ? Order::VW : Order::WV);
        sink += J(0, 0);
      }
    }
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(NoAllocation, JacobiansOfEveryLinkAndAPoint) {
  std::mt19937 rng(31);
  const std::vector<Robot> robots = {random_dh_robot(rng, 7, DHConvention::Modified),
                                     random_poe_robot(rng, 6, PoeForm::Space)};
  for (const Robot& robot : robots) {
    Workspace ws(robot);
    std::vector<FrameOnLink> frames = robot.link_frames();
    frames.push_back(robot.point("link2", Eigen::Vector3d(0.1, 0.0, 0.2)));
    std::vector<double> J(frames.size() * 6 * robot.dof()), T(frames.size() * 16);
    const Eigen::VectorXd q = random_q(rng, robot.dof());
    const long before = allocations.load();
    for (int k = 0; k < 100; ++k) {
      for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
        robot.jacobians(q, frame, ws, frames, J.data(), k % 2 ? T.data() : nullptr, k % 2 ? Order::VW : Order::WV);
      }
    }
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_TRUE(std::isfinite(J[0] + T[0]));
  }
}

TEST(NoAllocation, CounterCounts) {
  // A direct call of the replaceable operator new, which the compiler may not elide as it
  // may a new-expression.
  const long before = allocations.load();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(allocations.load() - before, 1);
}

}  // namespace
}  // namespace diffkin::test
