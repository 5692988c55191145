cmake_minimum_required(VERSION 3.18)
project(diffkin_python LANGUAGES CXX)

find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(nanobind CONFIG REQUIRED)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy; print(numpy.get_include())"
                OUTPUT_VARIABLE NUMPY_INCLUDE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../cpp ${CMAKE_CURRENT_BINARY_DIR}/diffkin_cpp EXCLUDE_FROM_ALL)

nanobind_add_module(_core NB_STATIC src/bindings.cpp src/analysis.cpp src/ik.cpp)
target_link_libraries(_core PRIVATE diffkin::diffkin)
target_include_directories(_core PRIVATE ${NUMPY_INCLUDE_DIR})
# One build for every x86-64 processor: the kernel carries every SIMD level and chooses at run
# time (spec/CONVENTIONS.md §14). DIFFKIN_NATIVE builds for this machine's processor alone.
option(DIFFKIN_NATIVE "Build for this machine's processor alone (-march=native, no run-time dispatch)" OFF)
target_compile_options(_core PRIVATE -O3 $<$<BOOL:${DIFFKIN_NATIVE}>:-march=native>)
target_compile_definitions(_core PRIVATE DIFFKIN_SEPARATE_KERNEL $<$<BOOL:${DIFFKIN_NATIVE}>:DIFFKIN_SIMD_DISPATCH=0>)
# The kernel's levels compiled once, with the bindings (kernel/levels.hpp).
set_source_files_properties(src/bindings.cpp PROPERTIES COMPILE_DEFINITIONS DIFFKIN_KERNEL_IMPLEMENTATION)
install(TARGETS _core LIBRARY DESTINATION diffkin)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../models/ DESTINATION diffkin/models FILES_MATCHING PATTERN "*.json")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/../spec/model.schema.json DESTINATION diffkin)

# The type stub of the compiled module, made by nanobind's stubgen from the module just built
# and installed beside it; private names too, which the package's own modules call.
nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core
                  INCLUDE_PRIVATE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION diffkin)
