# Out-of-tree consumer: proves that an installed raycontact works through find_package.
cmake_minimum_required(VERSION 3.20)
project(raycontact_consumer LANGUAGES CXX)
find_package(raycontact 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE raycontact::raycontact)
