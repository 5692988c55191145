# The libFuzzer targets of diffkin's readers, a project of its own over the library's CMake
# target, built with Clang under AddressSanitizer and UndefinedBehaviorSanitizer:
#   fuzz_model    model-file text (diffkin::load_json)
#   fuzz_urdf     URDF text (diffkin::urdf::from_urdf)
#   fuzz_request  conformance-request text (the runner's reading and evaluation)
# `make test-fuzz` builds them into build/fuzz and runs each for a bounded time; `make fuzz`
# runs them longer. The seeds come from cpp/fuzz/seeds.py.
cmake_minimum_required(VERSION 3.16)
project(diffkin_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "diffkin_fuzz: libFuzzer needs Clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
set(DIFFKIN_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(DIFFKIN_INSTALL OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. diffkin)

set(sanitizers address,undefined)
set(flags -fno-sanitize-recover=undefined -g -O0 -fno-omit-frame-pointer -Wall -Wextra -Wpedantic)
# The kernel's levels compiled once (kernel/levels.hpp), instrumented like the targets.
add_library(diffkin_fuzz_kernel STATIC kernel.cpp)
target_link_libraries(diffkin_fuzz_kernel PUBLIC diffkin::diffkin)
target_compile_definitions(diffkin_fuzz_kernel PUBLIC DIFFKIN_SEPARATE_KERNEL PRIVATE DIFFKIN_KERNEL_IMPLEMENTATION)
target_compile_options(diffkin_fuzz_kernel PRIVATE -fsanitize=fuzzer-no-link,${sanitizers} ${flags})
foreach(name fuzz_model fuzz_urdf fuzz_request)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE diffkin_fuzz_kernel)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${sanitizers} ${flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${sanitizers})
endforeach()
