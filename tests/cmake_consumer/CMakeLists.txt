# A separate CMake project that uses an installed tactex through find_package.
cmake_minimum_required(VERSION 3.22)
project(tactex_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(tactex REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tactex::hal)
