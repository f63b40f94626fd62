# Benchmarks (docs/performance.md). Not part of the tests; run them with bench/run.sh and
# bench/peers/run.sh.
#
#   adrcsm_core_bench  Google Benchmark: reaching laws, controller update() per observer
#   adrcsm_loop_bench  Google Benchmark: closed-loop throughput, library vs hand-fused loop
#   adrcsm_loop        plain program: the peer comparison's adrcsm side

# The peer reference needs only the simulator.
add_executable(adrcsm_loop peers/adrcsm_loop.cpp)
target_include_directories(adrcsm_loop PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrcsm_loop PRIVATE adrcsm_sim adrcsm_warnings)

# Google Benchmark (Debian: libbenchmark-dev). Without it the two benchmarks are skipped, so
# that a tree without it still configures.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "adrcsm: Google Benchmark not found; adrcsm_core_bench and adrcsm_loop_bench "
                 "are not built (apt-get install libbenchmark-dev)")
  return()
endif()

add_executable(adrcsm_core_bench core_bench.cpp)
target_link_libraries(adrcsm_core_bench PRIVATE adrcsm::adrcsm benchmark::benchmark
                      adrcsm_warnings)

add_executable(adrcsm_loop_bench loop_bench.cpp)
target_include_directories(adrcsm_loop_bench PRIVATE ${PROJECT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrcsm_loop_bench PRIVATE adrcsm_sim benchmark::benchmark adrcsm_warnings)
