# A project that uses an installed lpvbox's highway application (tests/packaging).
cmake_minimum_required(VERSION 3.25)
project(lpvbox_highway_consumer LANGUAGES CXX)

find_package(lpvbox 0.1 REQUIRED COMPONENTS highway)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lpvbox::highway)
