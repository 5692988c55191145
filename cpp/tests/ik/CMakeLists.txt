# The GoogleTest suite of diffkin::ik (cpp/include/diffkin/ik.hpp), a project of its own
# over the library's CMake target: `make test-ik-cpp` builds and runs it.
cmake_minimum_required(VERSION 3.16)
project(diffkin_ik_tests LANGUAGES CXX)
set(DIFFKIN_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_INSTALL OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. diffkin)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
set(tests_dir ${CMAKE_CURRENT_SOURCE_DIR}/..)
foreach(name test_ik test_ik_no_allocation)
  add_executable(${name} ${tests_dir}/${name}.cpp)
  target_link_libraries(${name} PRIVATE diffkin::diffkin GTest::gtest_main pthread)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(${name} PRIVATE DIFFKIN_SPEC_DIR="${tests_dir}/../../spec")
  gtest_discover_tests(${name})
endforeach()

# The C++ example of docs/ik.md, run as a test.
add_executable(ik_example ${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/cpp-ik/main.cpp)
target_link_libraries(ik_example PRIVATE diffkin::diffkin pthread)
add_test(NAME ik_example COMMAND ik_example ${tests_dir}/../../spec/vectors/urdf/panda.urdf)
