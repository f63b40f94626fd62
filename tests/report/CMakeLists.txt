# Needs find_package(GTest) and include(GoogleTest) in the parent; gnuplot on PATH at run time.
add_executable(figures_test figures_test.cpp)
target_link_libraries(figures_test PRIVATE adrcsm_report adrcsm_test_support GTest::gtest_main)
if(TARGET adrcsm_warnings)
  target_link_libraries(figures_test PRIVATE adrcsm_warnings)
endif()
gtest_discover_tests(figures_test DISCOVERY_TIMEOUT 30)

add_executable(output_dir_test output_dir_test.cpp)
target_link_libraries(output_dir_test PRIVATE adrcsm_writers adrcsm_test_support GTest::gtest_main)
if(TARGET adrcsm_warnings)
  target_link_libraries(output_dir_test PRIVATE adrcsm_warnings)
endif()
gtest_discover_tests(output_dir_test DISCOVERY_TIMEOUT 30)
