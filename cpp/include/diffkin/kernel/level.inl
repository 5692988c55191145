// One level of the kernel, in the namespace and target that kernel/levels.hpp opens for it,
// with DIFFKIN_KERNEL_LANES doubles a pack. No include guard: it is included once per level.
#include "pack.inl"
#include "sincos.inl"
#include "lanes.inl"
#include "stream.inl"
#include "walk.inl"
#include "evaluate.inl"
