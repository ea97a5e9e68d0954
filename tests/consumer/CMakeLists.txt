# A project of a user of revisit: find_package(revisit) against an installed tree, one call of
# the front door (tests/CMakeLists.txt's package_consumer runs it).
cmake_minimum_required(VERSION 3.25)
project(revisit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(revisit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE revisit::revisit)
