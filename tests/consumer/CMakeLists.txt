# A tiny outside project: proves that an installed regionmill is usable with
# find_package(regionmill) and regionmill::regionmill.
cmake_minimum_required(VERSION 3.18)
project(regionmill_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(regionmill REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE regionmill::regionmill)
