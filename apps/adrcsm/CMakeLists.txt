add_executable(adrcsm_cli main.cpp run.cpp reproduce.cpp)
set_target_properties(adrcsm_cli PROPERTIES OUTPUT_NAME adrcsm)
target_include_directories(adrcsm_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(adrcsm_cli PRIVATE adrcsm_scenario adrcsm_writers adrcsm_report CLI11::CLI11
                      Boost::headers fmt::fmt nlohmann_json::nlohmann_json adrcsm_warnings)
target_compile_definitions(adrcsm_cli PRIVATE
  ADRCSM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios/paper")
install(TARGETS adrcsm_cli)
