# Plants, references, the closed loop and its metrics.
add_library(adrcsm_sim STATIC
  sim/any_controller.cpp sim/joint_pair.cpp sim/metrics.cpp sim/paper_plants.cpp
  sim/instruments.cpp sim/parameters.cpp sim/plant.cpp sim/reference.cpp sim/simulate.cpp
  sim/state_space.cpp sim/data_reference.cpp)
target_include_directories(adrcsm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrcsm_sim PUBLIC adrcsm::adrcsm PRIVATE Boost::headers muparser::muparser
                      Eigen3::Eigen adrcsm_warnings)

# Scenario files.
add_library(adrcsm_scenario STATIC scenario/controller_reader.cpp scenario/factories.cpp scenario/nesting.cpp scenario/overrides.cpp
            scenario/plant_reader.cpp scenario/reader.cpp scenario/report_keys.cpp scenario/sanity.cpp scenario/scenario.cpp scenario/schema_docs.cpp
            scenario/sections.hpp)
target_link_libraries(adrcsm_scenario PUBLIC adrcsm_sim PRIVATE tomlplusplus::tomlplusplus
                      adrcsm_warnings)

# Traces, metrics.json, summary.md; figures through gnuplot.
add_library(adrcsm_writers STATIC report/mat.cpp report/output_dir.cpp report/writers.cpp)
target_link_libraries(adrcsm_writers PUBLIC adrcsm_sim PRIVATE fmt::fmt nlohmann_json::nlohmann_json
                      adrcsm_warnings)
# .mat outputs through Debian's libmatio (docs/matlab.md).
if(ADRCSM_WITH_MATLAB)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
  target_link_libraries(adrcsm_writers PRIVATE PkgConfig::MATIO)
  target_compile_definitions(adrcsm_writers PRIVATE ADRCSM_WITH_MATLAB=1)
endif()
add_subdirectory(report)

# The runner: scenarios to outputs, reaching-time and band analyses and the reproduction
# report, as a library that the command and the tests call in-process.
add_library(adrcsm_run STATIC run/band.cpp run/band_study.cpp run/band_text.cpp run/law_options.cpp run/noise_study.cpp
            run/reaching.cpp run/reaching_scenario.cpp run/reproduce.cpp run/runner.cpp
            run/runner_parts.hpp)
target_link_libraries(adrcsm_run PUBLIC adrcsm_scenario adrcsm_writers adrcsm_report
                      PRIVATE Boost::headers fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                              adrcsm_warnings)
# adrcsm sweep: grids and Monte Carlo draws of a scenario on threads and MPI ranks.
add_library(adrcsm_sweep STATIC sweep/figures.cpp sweep/mat.cpp sweep/parallel.cpp sweep/report.cpp
            sweep/spec.cpp sweep/stats.cpp sweep/sweep.cpp sweep/sweep_outputs.cpp sweep/swept_keys.cpp
            sweep/the_sweep.hpp)
target_link_libraries(adrcsm_sweep PUBLIC adrcsm_run
                      PRIVATE fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                              adrcsm_warnings)
# adrcsm tune: gains by NLopt's derivative-free optimisers over the runner's simulations.
add_library(adrcsm_tune STATIC tune/problem.cpp tune/report.cpp tune/spec.cpp tune/tune.cpp)
target_link_libraries(adrcsm_tune PUBLIC adrcsm_sweep
                      PRIVATE NLopt::nlopt muparser::muparser fmt::fmt nlohmann_json::nlohmann_json
                              tomlplusplus::tomlplusplus adrcsm_warnings)
option(ADRCSM_WITH_MPI "Build adrcsm sweep with MPI" OFF)
if(ADRCSM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(adrcsm_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(adrcsm_sweep PRIVATE ADRCSM_WITH_MPI=1)
endif()

# The adrcsm command's shared flags, its first word and its keys command (CLI11 wiring).
add_library(adrcsm_cli_support STATIC cli/command_word.cpp cli/flags.cpp cli/keys.cpp cli/print.cpp)
target_link_libraries(adrcsm_cli_support PUBLIC adrcsm_run CLI11::CLI11 PRIVATE adrcsm_warnings)
