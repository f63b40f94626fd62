# Plants, references, the closed loop and its metrics.
add_library(adrcsm_sim STATIC
  sim/any_controller.cpp sim/joint_pair.cpp sim/metrics.cpp sim/paper_plants.cpp
  sim/plant.cpp sim/reference.cpp sim/simulate.cpp)
target_include_directories(adrcsm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrcsm_sim PUBLIC adrcsm::adrcsm PRIVATE muparser::muparser adrcsm_warnings)

# Scenario files.
add_library(adrcsm_scenario STATIC scenario/factories.cpp scenario/overrides.cpp
            scenario/reader.cpp scenario/scenario.cpp)
target_link_libraries(adrcsm_scenario PUBLIC adrcsm_sim PRIVATE tomlplusplus::tomlplusplus
                      adrcsm_warnings)

# Traces, metrics.json, summary.md; figures through gnuplot.
add_library(adrcsm_writers STATIC report/writers.cpp)
target_link_libraries(adrcsm_writers PUBLIC adrcsm_sim PRIVATE fmt::fmt nlohmann_json::nlohmann_json
                      adrcsm_warnings)
add_subdirectory(report)
