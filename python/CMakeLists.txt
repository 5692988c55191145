cmake_minimum_required(VERSION 3.18)
project(diffkin_python LANGUAGES CXX)

find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(nanobind CONFIG REQUIRED)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../cpp ${CMAKE_CURRENT_BINARY_DIR}/diffkin_cpp EXCLUDE_FROM_ALL)

nanobind_add_module(_core NB_STATIC src/bindings.cpp)
target_link_libraries(_core PRIVATE diffkin::diffkin)
target_compile_options(_core PRIVATE -O3)
install(TARGETS _core LIBRARY DESTINATION diffkin)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../models/ DESTINATION diffkin/models FILES_MATCHING PATTERN "*.json")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/../spec/model.schema.json DESTINATION diffkin)
