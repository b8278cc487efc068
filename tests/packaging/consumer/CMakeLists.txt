# A project that uses an installed lpvbox, as a downstream user would (tests/packaging).
cmake_minimum_required(VERSION 3.25)
project(lpvbox_consumer LANGUAGES CXX)

find_package(lpvbox 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lpvbox::lpvbox)
