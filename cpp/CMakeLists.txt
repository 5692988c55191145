cmake_minimum_required(VERSION 3.16)
project(diffkin VERSION 0.1.0 LANGUAGES CXX)

# diffkin's own build, or a part of another project's (add_subdirectory, FetchContent): its
# tests, tools and install rules are on by default only in the first.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(DIFFKIN_TOP_LEVEL ON)
else()
  set(DIFFKIN_TOP_LEVEL OFF)
endif()
option(DIFFKIN_INSTALL "Install the headers, the models, the CMake package and the pkg-config files" ${DIFFKIN_TOP_LEVEL})
option(DIFFKIN_BUILD_TOOLS "Build the conformance runner" ${DIFFKIN_TOP_LEVEL})
option(DIFFKIN_HEADER_CHECK "With the tests, compile each header alone (make test-headers; some 2.5 CPU minutes)" ON)
option(DIFFKIN_IO "diffkin::io and diffkin::diffkin: model files (nlohmann-json) and URDF (tinyxml2)" ON)
# The tests follow CMake's BUILD_TESTING (include(CTest), on by default) in diffkin's own
# build and are off in another project's; DIFFKIN_BUILD_TESTS, when given, decides instead.
if(DIFFKIN_TOP_LEVEL)
  include(CTest)
endif()
if(NOT DEFINED DIFFKIN_BUILD_TESTS)
  if(DIFFKIN_TOP_LEVEL AND BUILD_TESTING)
    set(DIFFKIN_BUILD_TESTS ON)
  else()
    set(DIFFKIN_BUILD_TESTS OFF)
  endif()
endif()
if((DIFFKIN_BUILD_TESTS OR DIFFKIN_BUILD_TOOLS) AND NOT DIFFKIN_IO)
  message(FATAL_ERROR "diffkin: the tests and the conformance runner read model files: they need DIFFKIN_IO=ON")
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# diffkin::core: kinematics, Jacobians, analysis and the SIMD levels (<diffkin/core.hpp>) and
# inverse kinematics (<diffkin/ik.hpp>), on Eigen alone.
add_library(diffkin_core INTERFACE)
add_library(diffkin::core ALIAS diffkin_core)
set_target_properties(diffkin_core PROPERTIES EXPORT_NAME core)
target_compile_features(diffkin_core INTERFACE cxx_std_17)
target_include_directories(diffkin_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(diffkin_core INTERFACE Eigen3::Eigen Threads::Threads)

# diffkin::io: the core, model files (nlohmann-json), URDF (tinyxml2) and the built-in models
# by name; diffkin::diffkin is the whole library (<diffkin/diffkin.hpp>). A project that has
# made these targets itself (python/CMakeLists.txt, from PyPI's packages) keeps its own.
if(DIFFKIN_IO)
  if(NOT TARGET nlohmann_json::nlohmann_json)
    find_package(nlohmann_json 3.10 REQUIRED)
  endif()
  if(NOT TARGET tinyxml2::tinyxml2)
    find_package(tinyxml2 REQUIRED)
  endif()
  add_library(diffkin_io INTERFACE)
  add_library(diffkin::io ALIAS diffkin_io)
  set_target_properties(diffkin_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(diffkin_io INTERFACE diffkin_core nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
  # Where diffkin::load("ur5") finds the built-in models: the source tree, or the installed
  # copy relative to wherever the package now is (the exported $<INSTALL_PREFIX> is the
  # prefix that find_package found, so that the prefix may move).
  target_compile_definitions(diffkin_io INTERFACE
    "$<BUILD_INTERFACE:DIFFKIN_MODELS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/../models\">"
    "$<INSTALL_INTERFACE:DIFFKIN_MODELS_DIR=\"$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/diffkin/models\">")
  add_library(diffkin INTERFACE)
  add_library(diffkin::diffkin ALIAS diffkin)
  target_link_libraries(diffkin INTERFACE diffkin_io)
endif()

if(DIFFKIN_INSTALL)
  include(cmake/install.cmake)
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
    tests/test_analysis.cpp
    tests/test_link_frames.cpp
    tests/test_long_chain.cpp
    tests/test_hardening.cpp
    tests/test_concurrency.cpp
    tests/test_kernel.cpp
    tests/test_names.cpp)
  # The thread pool and batches from several threads at once, alone: the program that
  # make test-cpp-tsan builds with ThreadSanitizer (not built by default).
  add_executable(diffkin_thread_tests EXCLUDE_FROM_ALL
    tests/main.cpp
    tests/test_batch.cpp
    tests/test_concurrency.cpp
    tests/test_kernel.cpp)
  foreach(program diffkin_tests diffkin_thread_tests)
    target_link_libraries(${program} PRIVATE diffkin GTest::gtest pthread)
    target_compile_options(${program} PRIVATE -Wall -Wextra -Wpedantic)
    # The kernel's levels compiled once, in test_kernel.cpp (kernel/levels.hpp), not in every file.
    target_compile_definitions(${program} PRIVATE DIFFKIN_SEPARATE_KERNEL
      DIFFKIN_SPEC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../spec"
      DIFFKIN_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
  endforeach()
  # The no-allocation test compiles the kernel's levels in its own file (its main.cpp, shared
  # with diffkin_tests, does not).
  set_source_files_properties(tests/test_kernel.cpp tests/test_no_allocation.cpp PROPERTIES COMPILE_DEFINITIONS DIFFKIN_KERNEL_IMPLEMENTATION)
  # The test files that compile the kernel's levels (test_kernel.cpp, test_no_allocation.cpp,
  # direct_path.cpp) may take options of their own: make test-cpp-clang gives -O0, since
  # Clang's AddressSanitizer at -O1 takes over ten minutes on the kernel.
  set(DIFFKIN_KERNEL_TEST_OPTIONS "" CACHE STRING
    "Compiler options for the test files that compile the kernel's levels (tests/test_kernel.cpp, tests/test_no_allocation.cpp, tests/direct_path.cpp), after the others")
  if(DIFFKIN_KERNEL_TEST_OPTIONS)
    separate_arguments(kernel_test_options UNIX_COMMAND "${DIFFKIN_KERNEL_TEST_OPTIONS}")
    set_source_files_properties(tests/test_kernel.cpp tests/test_no_allocation.cpp tests/direct_path.cpp
                                PROPERTIES COMPILE_OPTIONS "${kernel_test_options}")
  endif()
  add_executable(diffkin_alloc_test tests/main.cpp tests/test_no_allocation.cpp)
  target_link_libraries(diffkin_alloc_test PRIVATE diffkin GTest::gtest)
  target_compile_definitions(diffkin_alloc_test PRIVATE DIFFKIN_SEPARATE_KERNEL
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
  # compiled for AVX-512 and for AVX2 (tests/direct_path.cpp says why compiled only).
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    foreach(arch skylake-avx512 haswell)
      add_library(diffkin_direct_${arch} OBJECT tests/direct_path.cpp)
      target_link_libraries(diffkin_direct_${arch} PRIVATE diffkin)
      target_compile_options(diffkin_direct_${arch} PRIVATE -march=${arch})
      target_compile_definitions(diffkin_direct_${arch} PRIVATE DIFFKIN_SIMD_DISPATCH=0)
    endforeach()
  endif()
endif()
if(DIFFKIN_BUILD_TESTS AND DIFFKIN_HEADER_CHECK)
  # Every header compiles alone: a translation unit per header (tests/header_alone.cpp.in) that
  # includes only it, so that a header that forgets an include fails the build. The kernel's
  # levels are compiled elsewhere (DIFFKIN_SEPARATE_KERNEL), not in each of these; the umbrella
  # headers, which the tests include first, are left out.
  file(GLOB_RECURSE diffkin_headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include
       ${CMAKE_CURRENT_SOURCE_DIR}/include/diffkin/*.hpp)
  list(REMOVE_ITEM diffkin_headers diffkin/diffkin.hpp diffkin/core.hpp diffkin/analysis.hpp)
  set(header_units)
  foreach(DIFFKIN_HEADER ${diffkin_headers})
    string(MAKE_C_IDENTIFIER ${DIFFKIN_HEADER} unit)
    configure_file(tests/header_alone.cpp.in header_alone/${unit}.cpp @ONLY)
    list(APPEND header_units ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${unit}.cpp)
  endforeach()
  add_library(diffkin_header_alone OBJECT ${header_units})
  target_link_libraries(diffkin_header_alone PRIVATE diffkin)
  target_compile_options(diffkin_header_alone PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(diffkin_header_alone PRIVATE DIFFKIN_SEPARATE_KERNEL)
endif()
