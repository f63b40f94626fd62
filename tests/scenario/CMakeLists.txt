function(adrcsm_scenario_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE adrcsm_scenario adrcsm_warnings adrcsm_test_support
                        GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

# Scenario files: the reader, overrides and factories.
adrcsm_scenario_test(scenario_test)

# The key tables of docs/scenarios.md are the generated ones.
adrcsm_scenario_test(schema_docs_test)
target_compile_definitions(schema_docs_test PRIVATE ADRCSM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
