# An outside project that uses the installed package, as an Embree application would.
cmake_minimum_required(VERSION 3.25)
project(hfembree_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hfembree CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hfembree::hfembree)
