// The kernel's SIMD levels compiled once for the three fuzz targets (kernel/levels.hpp:
// DIFFKIN_SEPARATE_KERNEL in every target, DIFFKIN_KERNEL_IMPLEMENTATION here).
#include <diffkin/diffkin.hpp>
