# A project outside tdoa that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(tdoa_consumer LANGUAGES CXX)

find_package(tdoa 0.1 REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE tdoa::tdoa)
