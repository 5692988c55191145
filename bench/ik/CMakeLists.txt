# The inverse-kinematics benchmark against KDL (Debian's liborocos-kdl-dev): `make bench-ik`.
cmake_minimum_required(VERSION 3.16)
project(diffkin_ik_bench LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(orocos_kdl REQUIRED)
set(DIFFKIN_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_INSTALL OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../cpp diffkin)

# Everything compiled as Debian built KDL, for the x86-64 baseline: KDL's solvers hold Eigen
# members, and liborocos-kdl binds to the program's own instances of Eigen's templates, so
# that AVX-512 code compiled with -march=native ran on KDL's 16-byte aligned vectors and
# crashed. diffkin is thus timed without the wider SIMD of -march=native.
add_library(kdl_solvers STATIC kdl_solvers.cpp)
target_include_directories(kdl_solvers SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kdl_solvers PRIVATE ${orocos_kdl_LIBRARIES})
target_compile_options(kdl_solvers PRIVATE -O3)

add_executable(ik_bench ik_bench.cpp)
target_link_libraries(ik_bench PRIVATE diffkin::diffkin kdl_solvers pthread)
target_compile_options(ik_bench PRIVATE -O3)
