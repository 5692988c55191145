# A downstream project that reads no files: it asks for diffkin's core alone, so that neither
# nlohmann-json nor tinyxml2 is looked for, included or linked.
cmake_minimum_required(VERSION 3.16)
project(diffkin_core_consumer LANGUAGES CXX)
find_package(diffkin 0.1 REQUIRED COMPONENTS core)
add_executable(core_consumer main.cpp)
target_link_libraries(core_consumer PRIVATE diffkin::core)
