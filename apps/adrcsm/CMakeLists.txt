add_executable(adrcsm_cli main.cpp law_commands.cpp)
set_target_properties(adrcsm_cli PROPERTIES OUTPUT_NAME adrcsm)
target_link_libraries(adrcsm_cli PRIVATE adrcsm_tune adrcsm_cli_support CLI11::CLI11 nlohmann_json::nlohmann_json
                      adrcsm_warnings)
target_compile_definitions(adrcsm_cli PRIVATE
  ADRCSM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios/paper" ADRCSM_VERSION="${PROJECT_VERSION}")
install(TARGETS adrcsm_cli)
