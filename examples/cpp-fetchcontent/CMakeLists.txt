# A downstream project that builds diffkin as a part of itself with FetchContent (no install):
# diffkin is then a subproject, so its tests, tools and install rules are off, and GoogleTest
# is not needed. examples/cpp-consumer/check configures it with
# FETCHCONTENT_SOURCE_DIR_DIFFKIN set to this checkout, so that nothing is downloaded.
cmake_minimum_required(VERSION 3.18)
project(diffkin_fetchcontent_consumer LANGUAGES CXX)
include(FetchContent)
FetchContent_Declare(diffkin
  GIT_REPOSITORY https://github.com/diffkin/diffkin.git
  GIT_TAG main
  SOURCE_SUBDIR cpp)
FetchContent_MakeAvailable(diffkin)
add_executable(consumer ../cpp-consumer/main.cpp)
target_link_libraries(consumer PRIVATE diffkin::diffkin)
