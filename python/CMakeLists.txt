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
option(DIFFKIN_NATIVE "Optimise for this machine's processor (-march=native); off for portable wheels" ON)
target_compile_options(_core PRIVATE -O3 $<$<BOOL:${DIFFKIN_NATIVE}>:-march=native>)
install(TARGETS _core LIBRARY DESTINATION diffkin)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../models/ DESTINATION diffkin/models FILES_MATCHING PATTERN "*.json")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/../spec/model.schema.json DESTINATION diffkin)
