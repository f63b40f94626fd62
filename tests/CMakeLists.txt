find_package(GTest REQUIRED)
include(GoogleTest)

# tests/support/: the helpers and fixtures the tests share, included as "support/NAME.hpp".
add_library(adrcsm_test_support INTERFACE)
target_include_directories(adrcsm_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(adrcsm_test_support INTERFACE cxx_std_20)

# Test code need not be fast: in Release it is compiled at -O1 (the libraries it tests keep
# -O3), which takes about half the compile time of -O3 and gives the same IEEE results (no
# fast-math, no FMA contraction on the x86-64 baseline).
function(adrcsm_test_options name)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()

# One executable per test file: tests/<area>/<name>_test.cpp -> adrcsm_<name>_test.
function(adrcsm_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE adrcsm::adrcsm adrcsm_warnings adrcsm_test_support
                        GTest::gtest_main ${ARGN})
  adrcsm_test_options(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

# A test of a library under src/ (adrcsm_sim, adrcsm_scenario, ...): <dir>/<name>.cpp links
# `library` and the further targets given, and includes src/ headers as "sim/...", "scenario/...".
function(adrcsm_src_test name library)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library} adrcsm_warnings adrcsm_test_support
                        GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  adrcsm_test_options(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

adrcsm_test(reaching_laws_test core/reaching_laws_test.cpp)
# A test file of one law or one observer, tests/core/laws/NAME_test.cpp or
# tests/core/observers/NAME_test.cpp, is a test executable (law_NAME_test, observer_NAME_test)
# without an edit here.
file(GLOB adrcsm_part_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/laws/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/core/observers/*_test.cpp)
foreach(source ${adrcsm_part_tests})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(area ${source} DIRECTORY)
  get_filename_component(area ${area} NAME)
  string(REGEX REPLACE "s$" "" area ${area})
  adrcsm_test(${area}_${name} ${source})
endforeach()
adrcsm_test(observers_test core/observers_test.cpp)
target_compile_definitions(observers_test PRIVATE
                           ADRCSM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/core/data")
adrcsm_test(controller_test core/controller_test.cpp)
adrcsm_test(controller_n_test core/controller_n_test.cpp)
adrcsm_test(params_test core/params_test.cpp)
adrcsm_test(type_list_test core/type_list_test.cpp)
adrcsm_test(sampled_test core/sampled_test.cpp)
adrcsm_test(sampled_forms_test core/sampled_forms_test.cpp)

# The core compiles as firmware would: float, no exceptions, no RTTI, warnings as errors.
add_executable(embedded_check core/embedded_check.cpp)
target_link_libraries(embedded_check PRIVATE adrcsm::adrcsm)
target_compile_options(embedded_check PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Werror
                       -Wconversion -Wdouble-promotion)
add_test(NAME embedded_check COMMAND embedded_check)

# A type on a law list that is not a law is a compile error naming it.
add_test(NAME core_lists_name_a_bad_law
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR}/core/lists_compile_fail.cpp)
set_tests_properties(core_lists_name_a_bad_law PROPERTIES
  PASS_REGULAR_EXPRESSION "with L = NotALaw")
add_test(NAME core_lists_name_a_bad_observer
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -DADRCSM_BAD_OBSERVER
    -I${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/core/lists_compile_fail.cpp)
set_tests_properties(core_lists_name_a_bad_observer PROPERTIES
  PASS_REGULAR_EXPRESSION "with O = NotAnObserver")

# The C API from C99, strict: a loop around the nominal plant against the simulator's
# traces of tests/c_api/nominal.toml, bit for bit (run.cmake runs adrcsm, then the test).
add_executable(c_api_test c_api/c_api_test.c)
target_link_libraries(c_api_test PRIVATE adrcsm::c)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_api_test PRIVATE -Wall -Wextra -Werror -pedantic)
if(TARGET adrcsm_cli)
  add_test(NAME c_api_matches_the_simulator
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:adrcsm_cli> -DTEST=$<TARGET_FILE:c_api_test>
      -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/c_api/nominal.toml
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/c_api_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/c_api/run.cmake)
endif()

# .mat outputs read back in GNU Octave (tests/matlab/).
if(TARGET adrcsm_cli AND ADRCSM_WITH_MATLAB)
  find_program(ADRCSM_OCTAVE NAMES octave-cli octave REQUIRED)
  add_test(NAME mat_outputs_match_the_csvs_in_octave
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:adrcsm_cli> -DOCTAVE=${ADRCSM_OCTAVE}
      -DSCENARIOS=${PROJECT_SOURCE_DIR}/scenarios/paper
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/matlab_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/matlab/run.cmake)
  set_tests_properties(mat_outputs_match_the_csvs_in_octave PROPERTIES LABELS matlab)
endif()
if(TARGET adrcsm_cli AND TARGET adrcsm_mex)
  # The MEX controller in an Octave loop against the simulator's traces of the C API's
  # scenario (tests/c_api/nominal.toml).
  add_test(NAME mex_functions_match_the_simulator_in_octave
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:adrcsm_cli> -DOCTAVE=${ADRCSM_OCTAVE}
      -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/c_api/nominal.toml -DMEX_DIR=${CMAKE_BINARY_DIR}/matlab
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/mex_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/matlab/run_mex.cmake)
  set_tests_properties(mex_functions_match_the_simulator_in_octave PROPERTIES LABELS matlab)
endif()

# Another project finds the installed core with find_package(adrcsm).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package_work
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
    -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.cmake)

if(TARGET adrcsm_sim)
  add_subdirectory(sim)
  add_subdirectory(report)
  add_subdirectory(app)
  add_subdirectory(scenario)
  add_subdirectory(run)
  add_subdirectory(sweep)
  add_subdirectory(tune)
endif()
