cmake_minimum_required(VERSION 3.25)
project(adrcsm VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Active disturbance rejection with sliding modes and the brachistochrone reaching law")

option(ADRCSM_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(ADRCSM_BUILD_TOOLS "Build the simulator and the adrcsm command" ${PROJECT_IS_TOP_LEVEL})
option(ADRCSM_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(ADRCSM_BUILD_BENCH "Build the benchmarks (not run by the tests)" ${PROJECT_IS_TOP_LEVEL})
option(ADRCSM_WITH_PYTHON "Build the Python module (pybind11, numpy; docs/python.md)"
       ${PROJECT_IS_TOP_LEVEL})
option(ADRCSM_WITH_MATLAB "Build the MATLAB/Octave side: .mat outputs (libmatio; docs/matlab.md)"
       ${PROJECT_IS_TOP_LEVEL})

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Sanitizer and fuzzing builds (scripts/sanitize.sh, scripts/fuzz.sh; docs/testing.md).
# ADRCSM_SANITIZE instruments every target built here; any report stops the program
# (-fno-sanitize-recover=all), so a test or fuzz run with one fails.
set(ADRCSM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(ADRCSM_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; address,undefined)" OFF)
if(ADRCSM_FUZZ AND NOT ADRCSM_SANITIZE)
  set(ADRCSM_SANITIZE address,undefined)
endif()
if(ADRCSM_SANITIZE)
  add_compile_options(-fsanitize=${ADRCSM_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ADRCSM_SANITIZE})
endif()
if(ADRCSM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADRCSM_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Coverage feedback from every library the harnesses call; libFuzzer's main only in fuzz/.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The Python module and the MEX functions link the simulator's static libraries into
# shared objects.
if((ADRCSM_WITH_PYTHON OR ADRCSM_WITH_MATLAB) AND ADRCSM_BUILD_TOOLS)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

if(ADRCSM_BUILD_TESTS)
  enable_testing()  # before the subdirectories that add tests (tests/, python/)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- The header-only controller core: standard library only --------------------------
add_library(adrcsm INTERFACE)
add_library(adrcsm::adrcsm ALIAS adrcsm)
target_compile_features(adrcsm INTERFACE cxx_std_20)
target_include_directories(adrcsm INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# --- The core from C (include/adrcsm/adrcsm.h; docs/c_api.md): adrcsm::c static (position
# independent, for shared objects such as MEX files and S-functions too) and
# adrcsm::c_shared, both from one compilation. Standard library only, no exceptions, no
# RTTI, no heap.
add_library(adrcsm_c_objects OBJECT src/c_api/adrcsm_c.cpp)
target_link_libraries(adrcsm_c_objects PRIVATE adrcsm)
target_compile_options(adrcsm_c_objects PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra
                       -Wpedantic -Wconversion -Wno-sign-conversion)
# Only the adrcsm_* functions are exported (ADRCSM_C_API in adrcsm.h).
set_target_properties(adrcsm_c_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_library(adrcsm_c STATIC $<TARGET_OBJECTS:adrcsm_c_objects>)
add_library(adrcsm_c_shared SHARED $<TARGET_OBJECTS:adrcsm_c_objects>)
foreach(c_target adrcsm_c adrcsm_c_shared)
  # A C program needs the header and libm, nothing of C++ (no exceptions, RTTI or heap).
  target_include_directories(${c_target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${c_target} PUBLIC m)
  set_target_properties(${c_target} PROPERTIES OUTPUT_NAME adrcsm_c)
endforeach()
set_target_properties(adrcsm_c PROPERTIES EXPORT_NAME c)
set_target_properties(adrcsm_c_shared PROPERTIES EXPORT_NAME c_shared
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(adrcsm::c ALIAS adrcsm_c)
add_library(adrcsm::c_shared ALIAS adrcsm_c_shared)

install(TARGETS adrcsm adrcsm_c adrcsm_c_shared EXPORT adrcsmTargets)
install(DIRECTORY include/adrcsm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT adrcsmTargets NAMESPACE adrcsm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcsm)
configure_package_config_file(cmake/adrcsmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/adrcsmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcsm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adrcsmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adrcsmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/adrcsmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcsm)

# Warnings for the project's own targets.
add_library(adrcsm_warnings INTERFACE)
target_compile_options(adrcsm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
option(ADRCSM_WERROR "Treat the project's warnings as errors" OFF)
if(ADRCSM_WERROR)
  target_compile_options(adrcsm_warnings INTERFACE -Werror)
endif()

if(ADRCSM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ADRCSM_BUILD_TOOLS)
  # The simulator and the command use Debian's packages of these libraries.
  find_package(muparser REQUIRED CONFIG)
  find_package(tomlplusplus REQUIRED CONFIG)
  if(ADRCSM_SANITIZE)
    # Debian's toml++ is a compiled library, out of sight of the sanitizers and of
    # libFuzzer's coverage: sanitizer builds compile its parser into our targets instead,
    # with its internal asserts off as in Debian's release build of it (one of them fails
    # on input that the parser then rejects cleanly; fuzz/findings/README.md).
    set_property(TARGET tomlplusplus::tomlplusplus PROPERTY INTERFACE_COMPILE_OPTIONS
                 -DTOML_HEADER_ONLY=1 "-DTOML_ASSERT(expr)=static_cast<void>(0)")
  endif()
  find_package(fmt REQUIRED CONFIG)
  find_package(nlohmann_json REQUIRED CONFIG)
  find_package(CLI11 REQUIRED CONFIG)
  find_package(Boost 1.74 REQUIRED)
  # Eigen (libeigen3-dev): the linear plants' matrix exponential and eigenvalues.
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  # NLopt: the C library (libnlopt-dev) and its C++ header nlopt.hpp (libnlopt-cxx-dev).
  find_package(NLopt REQUIRED CONFIG)
  add_subdirectory(src)
  add_subdirectory(apps/adrcsm)
  if(ADRCSM_WITH_PYTHON)
    add_subdirectory(python)
  endif()
  # The MEX functions run inside Octave, which carries no sanitizer runtime.
  if(ADRCSM_WITH_MATLAB AND NOT ADRCSM_SANITIZE)
    add_subdirectory(matlab)
  endif()
endif()
if(ADRCSM_BUILD_BENCH AND ADRCSM_BUILD_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(ADRCSM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(docs/api)
if(ADRCSM_FUZZ)
  if(NOT ADRCSM_BUILD_TOOLS)
    message(FATAL_ERROR "ADRCSM_FUZZ needs ADRCSM_BUILD_TOOLS (the harnesses call src/)")
  endif()
  add_subdirectory(fuzz)
endif()
