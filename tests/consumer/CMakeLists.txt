# A tiny downstream project: proves find_package(strata) and strata::geometry work.
cmake_minimum_required(VERSION 3.25)
project(strata_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(strata REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE strata::geometry)
