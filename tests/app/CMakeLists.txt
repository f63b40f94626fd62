# Tests that run the adrcsm command as a user does.

# support/cli.hpp runs the adrcsm binary: the tests that include it link this, which names the
# binary (ADRCSM_CLI) and builds it before them.
add_library(adrcsm_test_cli INTERFACE)
target_link_libraries(adrcsm_test_cli INTERFACE adrcsm_test_support)
target_compile_definitions(adrcsm_test_cli INTERFACE ADRCSM_CLI="$<TARGET_FILE:adrcsm_cli>")
add_dependencies(adrcsm_test_cli adrcsm_cli)

add_executable(cli_test cli_test.cpp)
adrcsm_test_options(cli_test)
target_link_libraries(cli_test PRIVATE adrcsm_test_cli adrcsm::adrcsm adrcsm_warnings nlohmann_json::nlohmann_json
                      GTest::gtest_main)
# The project's version, which `adrcsm --version` must print.
target_compile_definitions(cli_test PRIVATE ADRCSM_PROJECT_VERSION="${PROJECT_VERSION}")
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 30)

add_executable(sweep_test sweep_test.cpp)
adrcsm_test_options(sweep_test)
target_link_libraries(sweep_test PRIVATE adrcsm_test_cli nlohmann_json::nlohmann_json
                      GTest::gtest_main)
# sim/random.hpp (header-only): the noise seed a sweep's run gets, computed by the test.
target_include_directories(sweep_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(ADRCSM_WITH_MPI)
  target_compile_definitions(sweep_test PRIVATE ADRCSM_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(sweep_test DISCOVERY_TIMEOUT 30)

add_executable(tune_test tune_test.cpp)
adrcsm_test_options(tune_test)
target_link_libraries(tune_test PRIVATE adrcsm_test_cli nlohmann_json::nlohmann_json
                      GTest::gtest_main)
gtest_discover_tests(tune_test DISCOVERY_TIMEOUT 30)

add_executable(loop_alloc_test loop_alloc_test.cpp)
adrcsm_test_options(loop_alloc_test)
target_link_libraries(loop_alloc_test PRIVATE adrcsm_sim adrcsm_test_support GTest::gtest_main)
target_include_directories(loop_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(loop_alloc_test DISCOVERY_TIMEOUT 30)

add_executable(edge_cases_test edge_cases_test.cpp)
adrcsm_test_options(edge_cases_test)
target_link_libraries(edge_cases_test PRIVATE adrcsm::adrcsm adrcsm_test_cli GTest::gtest_main)
# TIMEOUT: the reaching-time tests once hung (a loop that never ended near the subnormals).
gtest_discover_tests(edge_cases_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

add_executable(output_folder_test output_folder_test.cpp)
adrcsm_test_options(output_folder_test)
target_link_libraries(output_folder_test PRIVATE adrcsm_test_cli GTest::gtest_main)
gtest_discover_tests(output_folder_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

add_executable(memory_test memory_test.cpp)
adrcsm_test_options(memory_test)
target_link_libraries(memory_test PRIVATE adrcsm_test_cli GTest::gtest_main)
gtest_discover_tests(memory_test DISCOVERY_TIMEOUT 30)

# The main job of the Quick start: every paper scenario runs and writes its figures, and the
# report states no missed target, no figure problem and no run that stopped early.
# Not under the sanitizers (scripts/sanitize.sh leaves out the label main-job): the other
# tests run the same code paths there in a fraction of the time.
add_test(NAME reproduce_main_job
  COMMAND sh -c "rm -rf \"$1\" && \"$0\" -q reproduce --scenarios \"$2\" -o \"$1\" && test -s \"$1/report.md\" && ! grep -nE '[*][*]no[*][*]|[*][*]not computed[*][*]|^Figures: |stopped early' \"$1/report.md\""
    $<TARGET_FILE:adrcsm_cli> ${CMAKE_CURRENT_BINARY_DIR}/reproduce-out
    ${PROJECT_SOURCE_DIR}/scenarios/paper)
# COST: the longest test starts first, beside the others, not alone at the end.
set_tests_properties(reproduce_main_job PROPERTIES LABELS main-job TIMEOUT 300 COST 1000)

# Every example scenario is valid: `adrcsm check` on each (their runs are the docs' numbers).
file(GLOB ADRCSM_EXAMPLE_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/examples/*.toml)
add_test(NAME example_scenarios_check
  COMMAND sh -c "for f in \"$@\"; do \"$0\" -q check \"$f\" || exit 1; done"
    $<TARGET_FILE:adrcsm_cli> ${ADRCSM_EXAMPLE_SCENARIOS})
