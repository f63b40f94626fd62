# A test file of one plant model, plants/NAME_test.cpp, is the test plant_NAME_test without an
# edit here (plants/joint_pair_test.cpp is one).
# ADRCSM_OCTAVE: the plants checked against GNU Octave's control package run it, where found.
file(GLOB adrcsm_plant_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plants/*_test.cpp)
find_program(ADRCSM_OCTAVE NAMES octave-cli octave)
foreach(source ${adrcsm_plant_tests})
  get_filename_component(name ${source} NAME_WE)
  add_executable(plant_${name} ${source})
  target_compile_definitions(plant_${name} PRIVATE "ADRCSM_OCTAVE=\"${ADRCSM_OCTAVE}\"")
  target_link_libraries(plant_${name} PRIVATE adrcsm_sim adrcsm_warnings adrcsm_test_support
                        GTest::gtest_main)
  target_include_directories(plant_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  adrcsm_test_options(plant_${name})
  gtest_discover_tests(plant_${name} DISCOVERY_TIMEOUT 30)
endforeach()

# The closed loop and metrics.
adrcsm_src_test(simulate_test adrcsm_sim)
adrcsm_src_test(metrics_test adrcsm_sim)
adrcsm_src_test(sampled_band_test adrcsm_sim)
adrcsm_src_test(any_controller_test adrcsm_sim)
adrcsm_src_test(instruments_test adrcsm_sim)
adrcsm_src_test(data_reference_test adrcsm_sim adrcsm_scenario)
