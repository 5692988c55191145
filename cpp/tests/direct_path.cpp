// The direct path of a program built for one processor: compiled with -march=... and
// DIFFKIN_SIMD_DISPATCH=0 (cpp/CMakeLists.txt), it carries the scalar level and the one that
// the flags target, whose code then compiles without the levels' target attributes. Compiled
// only, since this processor may lack the target; the dispatched tests run the same code.
#include <diffkin/robot.hpp>
#include <diffkin/simd.hpp>

namespace diffkin::test {

std::size_t direct_path_levels() { return simd_levels().size(); }

void direct_path_batch(const Robot& robot, const double* Q, std::size_t N, double* J_hybrid, double* T_base_tip) {
  robot.jacobian_batch(Q, N, Frame::Hybrid, J_hybrid, T_base_tip);
}

}  // namespace diffkin::test
