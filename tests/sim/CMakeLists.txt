function(adrcsm_sim_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE adrcsm_sim adrcsm_warnings GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

adrcsm_sim_test(joint_pair_test)
