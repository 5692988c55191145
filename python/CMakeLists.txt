cmake_minimum_required(VERSION 3.18)
project(diffkin_python LANGUAGES CXX)

# The C++ library, the built-in models and the schema: beside python/ in a checkout, inside
# the sdist (pyproject.toml's sdist.force-include keeps them where they are to one another).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/CMakeLists.txt)
  set(DIFFKIN_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
else()
  get_filename_component(DIFFKIN_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
endif()

find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(nanobind CONFIG REQUIRED)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy; print(numpy.get_include())"
                OUTPUT_VARIABLE NUMPY_INCLUDE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)

# The C++ dependencies from the PyPI packages of the build environment (pyproject.toml's
# build requirements: cmeel-eigen and cmeel-tinyxml2 under site-packages/cmeel.prefix, the
# headers of nlohmann-json) where it has them, else from the system.
execute_process(COMMAND ${Python_EXECUTABLE} -c
                "import os, sys; print(';'.join(p for p in (os.path.join(d, 'cmeel.prefix') for d in sys.path) if os.path.isdir(p)))"
                OUTPUT_VARIABLE CMEEL_PREFIXES OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import nlohmann_json; print(nlohmann_json.get_include())"
                OUTPUT_VARIABLE NLOHMANN_JSON_INCLUDE_DIR RESULT_VARIABLE no_pypi_json
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
list(PREPEND CMAKE_PREFIX_PATH ${CMEEL_PREFIXES})
if(no_pypi_json EQUAL 0)
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
  target_include_directories(nlohmann_json::nlohmann_json INTERFACE ${NLOHMANN_JSON_INCLUDE_DIR})
else()
  find_package(nlohmann_json 3.10 REQUIRED)
  set(NLOHMANN_JSON_INCLUDE_DIR ${nlohmann_json_DIR})
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
message(STATUS "diffkin: Eigen from ${Eigen3_DIR}, nlohmann-json from ${NLOHMANN_JSON_INCLUDE_DIR}, tinyxml2 from ${tinyxml2_DIR}")
add_subdirectory(${DIFFKIN_ROOT}/cpp ${CMAKE_CURRENT_BINARY_DIR}/diffkin_cpp EXCLUDE_FROM_ALL)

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
install(DIRECTORY ${DIFFKIN_ROOT}/models/ DESTINATION diffkin/models FILES_MATCHING PATTERN "*.json")
install(FILES ${DIFFKIN_ROOT}/spec/model.schema.json DESTINATION diffkin)

# A tinyxml2 from PyPI lies in the build environment, which an isolated build deletes: the
# package then carries the library beside the extension, which finds it there ($ORIGIN).
# auditwheel repair keeps it inside the wheel; the system's stays the system's.
get_target_property(tinyxml2_type tinyxml2::tinyxml2 TYPE)
set(tinyxml2_from_pypi OFF)
foreach(prefix ${CMEEL_PREFIXES})
  string(FIND "${tinyxml2_DIR}" "${prefix}/" at)
  if(at EQUAL 0)
    set(tinyxml2_from_pypi ON)
  endif()
endforeach()
if(tinyxml2_from_pypi AND tinyxml2_type STREQUAL "SHARED_LIBRARY")
  install(FILES $<TARGET_SONAME_FILE:tinyxml2::tinyxml2> DESTINATION diffkin)
  set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
endif()

# The type stub of the compiled module, made by nanobind's stubgen from the module just built
# and installed beside it; private names too, which the package's own modules call.
nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core
                  INCLUDE_PRIVATE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION diffkin)
