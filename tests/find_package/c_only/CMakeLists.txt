# A project in C alone uses the installed C API (adrcsm::c brings the header and libm).
cmake_minimum_required(VERSION 3.25)
project(adrcsm_c_consumer LANGUAGES C)
find_package(adrcsm 0.1 REQUIRED CONFIG)
add_executable(c_consumer main.c)
target_link_libraries(c_consumer PRIVATE adrcsm::c)
set_target_properties(c_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
