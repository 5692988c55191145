// The SIMD levels: which the build carries and the processor runs, how one is chosen
// (DIFFKIN_SIMD, set_simd_level), and that every level gives the same results to rounding.
#include <cstdlib>

#include "support.hpp"

namespace diffkin::test {
namespace {

/// Restores the level in use when a test ends.
class LevelGuard {
 public:
  LevelGuard() : level_(simd_level()) {}
  ~LevelGuard() { set_simd_level(level_); }

 private:
  SimdLevel level_;
};

TEST(Simd, LevelsAreListedLowestFirstFromScalar) {
  const std::vector<SimdLevel> levels = simd_levels();
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(levels.front(), SimdLevel::Scalar);
  for (std::size_t i = 1; i < levels.size(); ++i) EXPECT_LT(levels[i - 1], levels[i]);
  for (SimdLevel level : levels) {
    EXPECT_TRUE(kernel::compiled_level(level) != nullptr);
    EXPECT_EQ(simd_level_of(simd_level_id(level)), level);
  }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  EXPECT_NE(std::find(levels.begin(), levels.end(), SimdLevel::SSE2), levels.end());  // x86-64's baseline
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    EXPECT_NE(std::find(levels.begin(), levels.end(), SimdLevel::AVX2), levels.end());
  }
#endif
}

TEST(Simd, TheEnvironmentOrTheBestLevelIsChosen) {
  const char* requested = std::getenv("DIFFKIN_SIMD");
  if (requested && *requested) {
    EXPECT_STREQ(simd_level_id(simd_level()), requested);
  } else {
    EXPECT_EQ(simd_level(), simd_levels().back());
  }
}

TEST(Simd, EveryLevelGivesTheSameResultsToRounding) {
  const LevelGuard guard;
  std::mt19937 rng(60);
  const std::vector<Robot> robots = {random_dh_robot(rng, 6, DHConvention::Standard),
                                     random_poe_robot(rng, 9, PoeForm::Body), load("panda")};
  for (const Robot& robot : robots) {
    const int n = robot.dof();
    const std::size_t N = 37;  // packs of every width, and a rest
    std::vector<double> Q(N * n);
    std::uniform_real_distribution<double> angle(-4.0, 4.0);
    for (double& x : Q) x = angle(rng);
    set_simd_level(SimdLevel::Scalar);
    std::vector<double> J_scalar(N * 6 * n), T_scalar(N * 16);
    robot.jacobian_batch(Q.data(), N, Frame::Body, J_scalar.data(), T_scalar.data(), Order::VW, 1);
    for (SimdLevel level : simd_levels()) {
      set_simd_level(level);
      ASSERT_EQ(simd_level(), level);
      std::vector<double> J(N * 6 * n), T(N * 16);
      robot.jacobian_batch(Q.data(), N, Frame::Body, J.data(), T.data(), Order::VW, 1);
      for (std::size_t i = 0; i < J.size(); ++i)
        ASSERT_NEAR(J[i], J_scalar[i], 1e-12) << simd_level_id(level) << " J " << i;
      for (std::size_t i = 0; i < T.size(); ++i)
        ASSERT_NEAR(T[i], T_scalar[i], 1e-12) << simd_level_id(level) << " T " << i;
      const Eigen::Map<const Eigen::VectorXd> q(Q.data() + 5 * n, n);
      const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_5(J_scalar.data() + 30 * n, 6,
                                                                                            n);
      expect_near(jacobian(robot, q, Frame::Body, Order::VW), J_5, 1e-12,
                  std::string("single path at ") + simd_level_id(level));
    }
  }
}

TEST(Simd, UnknownAndUnsupportedLevelsAreRefused) {
  const LevelGuard guard;
  try {
    simd_level_of("avx-2", "DIFFKIN_SIMD");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::unknown_simd_level);
    EXPECT_NE(std::string(e.what()).find("DIFFKIN_SIMD: expected one of scalar, sse2, avx2, avx512, got \"avx-2\""),
              std::string::npos)
        << e.what();
  }
  const std::vector<SimdLevel> levels = simd_levels();
  for (SimdLevel level : {SimdLevel::Scalar, SimdLevel::SSE2, SimdLevel::AVX2, SimdLevel::AVX512}) {
    if (std::find(levels.begin(), levels.end(), level) != levels.end()) continue;
    try {
      set_simd_level(level);
      FAIL() << simd_level_id(level);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), errc::unsupported_simd_level);
      EXPECT_NE(std::string(e.what()).find(simd_level_id(level)), std::string::npos) << e.what();
    }
  }
}

TEST(Simd, AnEnvironmentVariableItCannotFollowIsAnErrorAtFirstUse) {
  const LevelGuard guard;
  const char* before = std::getenv("DIFFKIN_SIMD");
  const std::string saved = before ? before : "";
  const Robot robot = load("ur5");
  Workspace ws(robot);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  for (const auto& [value, code] :
       {std::pair{"avx1024", errc::unknown_simd_level}, std::pair{"AVX2", errc::unknown_simd_level}}) {
    setenv("DIFFKIN_SIMD", value, 1);
    kernel::chosen_level().store(nullptr);  // as at the first evaluation of a process
    try {
      robot.fk(q, ws);
      FAIL() << value;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find("DIFFKIN_SIMD"), std::string::npos) << e.what();
    }
  }
  if (before)
    setenv("DIFFKIN_SIMD", saved.c_str(), 1);
  else
    unsetenv("DIFFKIN_SIMD");
  kernel::chosen_level().store(nullptr);
  EXPECT_NO_THROW(robot.fk(q, ws));
}

}  // namespace
}  // namespace diffkin::test
