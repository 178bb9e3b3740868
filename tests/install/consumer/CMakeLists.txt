# A downstream project: finds the installed curv with find_package and links curv::curv.
cmake_minimum_required(VERSION 3.25)
project(curv_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(curv 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE curv::curv)
