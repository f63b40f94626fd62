cmake_minimum_required(VERSION 3.25)
project(adrcsm_consumer LANGUAGES C CXX)
find_package(adrcsm 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE adrcsm::adrcsm)
# The C API, from C99: adrcsm::c links the C++ runtime it needs.
add_executable(c_consumer main.c)
target_link_libraries(c_consumer PRIVATE adrcsm::c)
set_target_properties(c_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
