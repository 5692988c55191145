# The C++ benchmark: diffkin, Pinocchio (the C++ library of the PyPI libpinocchio wheel, in
# .venv-peers), MuJoCo (the library and headers of the PyPI mujoco-core wheel, in .venv-peers)
# and KDL (Debian's liborocos-kdl-dev) in one Google Benchmark binary.
cmake_minimum_required(VERSION 3.16)
project(diffkin_bench LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(PEERS_PREFIX "" CACHE PATH "the cmeel.prefix folder of the peers' virtual environment")
set(MUJOCO_DIR "" CACHE PATH "the mujoco package folder of the peers' virtual environment")

find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

# Pinocchio, compiled as its wheel was (no -march=native: Eigen's alignment must match).
add_library(pinocchio_peer STATIC cpp/pinocchio_peer.cpp)
target_include_directories(pinocchio_peer SYSTEM PRIVATE ${PEERS_PREFIX}/include
  ${PEERS_PREFIX}/include/urdfdom_headers ${PEERS_PREFIX}/include/urdfdom)
target_compile_definitions(pinocchio_peer PRIVATE BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30
  BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12 PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
  PINOCCHIO_WITH_URDFDOM PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 PINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0
  PINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0)
target_link_libraries(pinocchio_peer PUBLIC benchmark::benchmark PRIVATE Eigen3::Eigen
  ${PEERS_PREFIX}/lib/libpinocchio_default.so ${PEERS_PREFIX}/lib/libpinocchio_parsers.so
  ${PEERS_PREFIX}/lib/liburdfdom_model.so)
target_compile_options(pinocchio_peer PRIVATE -O3)

file(GLOB MUJOCO_LIBRARY ${MUJOCO_DIR}/libmujoco.so.*)
if(NOT MUJOCO_LIBRARY OR NOT EXISTS ${MUJOCO_DIR}/include/mujoco/mujoco.h)
  message(FATAL_ERROR "MuJoCo's library and headers are not under MUJOCO_DIR (${MUJOCO_DIR}): scripts/setup bench installs them")
endif()
add_library(mujoco_peer STATIC cpp/mujoco_peer.cpp)
target_include_directories(mujoco_peer SYSTEM PRIVATE ${MUJOCO_DIR}/include)
target_link_libraries(mujoco_peer PUBLIC benchmark::benchmark PRIVATE ${MUJOCO_LIBRARY})
target_compile_options(mujoco_peer PRIVATE -O3)

add_library(kdl_peer STATIC cpp/kdl_peer.cpp)
target_include_directories(kdl_peer SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kdl_peer PUBLIC benchmark::benchmark PRIVATE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
target_compile_options(kdl_peer PRIVATE -O3)

# diffkin as users build it: for any x86-64 processor, every SIMD level inside and the best
# chosen at run time (diffkin_bench); and for this machine alone, -march=native with only the
# level it targets (diffkin_bench_native, the direct path), to measure what dispatch costs.
# diffkin reads URDF with the wheel's tinyxml2, the one urdfdom uses, so that one tinyxml2 is
# loaded.
foreach(variant diffkin_bench diffkin_bench_native)
  add_executable(${variant} cpp/diffkin_bench.cpp)
  target_include_directories(${variant} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cpp/include)
  target_include_directories(${variant} SYSTEM PRIVATE ${PEERS_PREFIX}/include)
  target_compile_definitions(${variant} PRIVATE DIFFKIN_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../spec"
    DIFFKIN_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
  target_link_libraries(${variant} PRIVATE pinocchio_peer mujoco_peer kdl_peer benchmark::benchmark Eigen3::Eigen
    nlohmann_json::nlohmann_json ${PEERS_PREFIX}/lib/libtinyxml2.so pthread)
  set_target_properties(${variant} PROPERTIES BUILD_RPATH "${PEERS_PREFIX}/lib;${MUJOCO_DIR}")
endforeach()
target_compile_options(diffkin_bench PRIVATE -O3)
target_compile_options(diffkin_bench_native PRIVATE -O3 -march=native)
target_compile_definitions(diffkin_bench_native PRIVATE DIFFKIN_SIMD_DISPATCH=0)
