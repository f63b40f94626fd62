# Tests that run the adrcsm command as a user does.
add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE adrcsm_warnings adrcsm_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(cli_test adrcsm_cli)
target_compile_definitions(cli_test PRIVATE ADRCSM_CLI="$<TARGET_FILE:adrcsm_cli>")
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 30)

add_executable(sweep_test sweep_test.cpp)
target_link_libraries(sweep_test PRIVATE adrcsm_test_support GTest::gtest_main)
add_dependencies(sweep_test adrcsm_cli)
target_compile_definitions(sweep_test PRIVATE ADRCSM_CLI="$<TARGET_FILE:adrcsm_cli>")
if(ADRCSM_WITH_MPI)
  target_compile_definitions(sweep_test PRIVATE ADRCSM_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(sweep_test DISCOVERY_TIMEOUT 30)

add_executable(loop_alloc_test loop_alloc_test.cpp)
target_link_libraries(loop_alloc_test PRIVATE adrcsm_sim adrcsm_test_support GTest::gtest_main)
target_include_directories(loop_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(loop_alloc_test DISCOVERY_TIMEOUT 30)

add_executable(edge_cases_test edge_cases_test.cpp)
target_link_libraries(edge_cases_test PRIVATE adrcsm::adrcsm adrcsm_test_support GTest::gtest_main)
add_dependencies(edge_cases_test adrcsm_cli)
target_compile_definitions(edge_cases_test PRIVATE ADRCSM_CLI="$<TARGET_FILE:adrcsm_cli>")
gtest_discover_tests(edge_cases_test DISCOVERY_TIMEOUT 30)
