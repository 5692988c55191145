cmake_minimum_required(VERSION 3.16)
project(diffkin VERSION 0.1.0 LANGUAGES CXX)

option(DIFFKIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DIFFKIN_INSTALL "Install the headers and the CMake package" ON)
option(DIFFKIN_BUILD_TOOLS "Build the conformance runner" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyxml2 REQUIRED)
include(GNUInstallDirs)

add_library(diffkin INTERFACE)
add_library(diffkin::diffkin ALIAS diffkin)
target_compile_features(diffkin INTERFACE cxx_std_17)
target_include_directories(diffkin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(diffkin INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
# Where diffkin::load("ur5") finds the built-in models: the source tree, or the installed copy.
target_compile_definitions(diffkin INTERFACE
  "$<BUILD_INTERFACE:DIFFKIN_MODELS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/../models\">"
  "$<INSTALL_INTERFACE:DIFFKIN_MODELS_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/diffkin/models\">")

if(DIFFKIN_INSTALL)
include(CMakePackageConfigHelpers)
install(TARGETS diffkin EXPORT diffkinTargets)
install(DIRECTORY include/diffkin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ../models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/diffkin/models FILES_MATCHING PATTERN "*.json")
install(EXPORT diffkinTargets NAMESPACE diffkin:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diffkin)
configure_package_config_file(cmake/diffkinConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diffkin)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/diffkinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diffkin)
endif()

if(DIFFKIN_BUILD_TOOLS)
  add_executable(diffkin_conformance tools/conformance.cpp)
  target_link_libraries(diffkin_conformance PRIVATE diffkin)
endif()

set(DIFFKIN_GTEST_SOURCE_DIR "" CACHE PATH
  "A GoogleTest source tree to build the tests with, for a compiler and C++ library that the installed GoogleTest was not built for (Clang with libc++: Debian's googletest, /usr/src/googletest)")
if(DIFFKIN_BUILD_TESTS)
  enable_testing()
  if(DIFFKIN_GTEST_SOURCE_DIR)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(${DIFFKIN_GTEST_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
    add_library(GTest::gtest ALIAS gtest)
  else()
    find_package(GTest REQUIRED)
  endif()
  add_executable(diffkin_tests
    tests/main.cpp
    tests/test_so3_se3.cpp
    tests/test_vectors.cpp
    tests/test_properties.cpp
    tests/test_errors.cpp
    tests/test_lesson.cpp
    tests/test_io.cpp
    tests/test_batch.cpp
    tests/test_simd.cpp
    tests/test_analysis.cpp)
  target_link_libraries(diffkin_tests PRIVATE diffkin GTest::gtest pthread)
  target_compile_options(diffkin_tests PRIVATE -Wall -Wextra -Wpedantic)
  # The kernel's levels compiled once, in test_batch.cpp (kernel/levels.hpp), not in every file.
  target_compile_definitions(diffkin_tests PRIVATE DIFFKIN_SEPARATE_KERNEL
    DIFFKIN_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../spec"
    DIFFKIN_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
  set_source_files_properties(tests/test_batch.cpp PROPERTIES COMPILE_DEFINITIONS DIFFKIN_KERNEL_IMPLEMENTATION)
  add_executable(diffkin_alloc_test tests/main.cpp tests/test_no_allocation.cpp)
  target_link_libraries(diffkin_alloc_test PRIVATE diffkin GTest::gtest)
  target_compile_definitions(diffkin_alloc_test PRIVATE
    DIFFKIN_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
  include(GoogleTest)
  # Every test once per SIMD level (DIFFKIN_SIMD), one build for all of them; a level the
  # processor does not run is skipped (exit status 77). The Simd tests also run without
  # DIFFKIN_SIMD, where the best level must be chosen.
  foreach(level scalar sse2 avx2 avx512)
    foreach(program diffkin_tests diffkin_alloc_test)
      gtest_discover_tests(${program} TEST_PREFIX "${level}." DISCOVERY_TIMEOUT 60
                           PROPERTIES ENVIRONMENT "DIFFKIN_SIMD=${level}" SKIP_RETURN_CODE 77)
    endforeach()
  endforeach()
  add_test(NAME default.Simd COMMAND diffkin_tests --gtest_filter=Simd.*)
  # The direct path of a program built for one processor (-march, DIFFKIN_SIMD_DISPATCH=0),
  # compiled for AVX-512 and for AVX2: it takes the levels' code without their target
  # attributes. Compiled only (this processor may lack AVX-512); the dispatched tests above
  # run the same code.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    foreach(arch skylake-avx512 haswell)
      add_library(diffkin_direct_${arch} OBJECT tests/test_simd.cpp)
      target_link_libraries(diffkin_direct_${arch} PRIVATE diffkin GTest::gtest)
      target_compile_options(diffkin_direct_${arch} PRIVATE -march=${arch})
      target_compile_definitions(diffkin_direct_${arch} PRIVATE DIFFKIN_SIMD_DISPATCH=0
        DIFFKIN_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../spec" DIFFKIN_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
    endforeach()
  endif()
endif()
