add_executable(adrcsm_cli main.cpp run.cpp reproduce.cpp sweep.cpp sweep_parallel.cpp)
set_target_properties(adrcsm_cli PROPERTIES OUTPUT_NAME adrcsm)
target_include_directories(adrcsm_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(adrcsm_cli PRIVATE adrcsm_scenario adrcsm_writers adrcsm_report CLI11::CLI11
                      Boost::headers fmt::fmt nlohmann_json::nlohmann_json adrcsm_warnings)
target_compile_definitions(adrcsm_cli PRIVATE
  ADRCSM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios/paper")
install(TARGETS adrcsm_cli)

# Optional: split sweeps across MPI ranks (Debian's libopenmpi-dev).
option(ADRCSM_WITH_MPI "Build adrcsm sweep with MPI" OFF)
if(ADRCSM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(adrcsm_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(adrcsm_cli PRIVATE ADRCSM_WITH_MPI=1)
endif()
