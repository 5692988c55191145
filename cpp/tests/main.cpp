// The test programs' main: the tests run at the SIMD level that DIFFKIN_SIMD names (ctest
// runs every test once per level, spec/CONVENTIONS.md §12), and a level this processor does
// not run skips them all (exit status 77, ctest's SKIP_RETURN_CODE).
#include <diffkin/simd.hpp>
#include <gtest/gtest.h>
#include <iostream>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  try {
    std::cout << "diffkin SIMD level: " << diffkin::simd_level_id(diffkin::simd_level()) << "\n";
  } catch (const diffkin::Error& e) {
    if (e.code() != diffkin::errc::unsupported_simd_level) throw;
    std::cout << "skipped: " << e.what() << "\n";
    return 77;
  }
  return RUN_ALL_TESTS();
}
