# A downstream project that uses an installed diffkin through find_package.
cmake_minimum_required(VERSION 3.16)
project(diffkin_consumer LANGUAGES CXX)
find_package(diffkin 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE diffkin::diffkin)
