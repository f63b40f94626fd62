# Tests that run the adrcsm command as a user does.
add_executable(sweep_test sweep_test.cpp)
target_link_libraries(sweep_test PRIVATE GTest::gtest_main)
add_dependencies(sweep_test adrcsm_cli)
target_compile_definitions(sweep_test PRIVATE ADRCSM_CLI="$<TARGET_FILE:adrcsm_cli>")
if(ADRCSM_WITH_MPI)
  target_compile_definitions(sweep_test PRIVATE ADRCSM_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(sweep_test DISCOVERY_TIMEOUT 30)
