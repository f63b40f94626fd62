# libFuzzer harnesses (configure with CXX=clang++ -DADRCSM_FUZZ=ON; scripts/fuzz.sh builds
# and runs them; docs/testing.md). Every library they call is built with address,undefined
# and coverage instrumentation by the top-level CMakeLists.txt; these add libFuzzer's main.
function(adrcsm_fuzzer name)
  add_executable(${name} ${name}.cpp fuzz_support.hpp)
  # muparser: the harnesses name the known finding of fuzz_support.hpp by its exception.
  target_link_libraries(${name} PRIVATE adrcsm_warnings muparser::muparser ${ARGN})
  # tests/support/scenarios.hpp: the seed scenarios the tests use too.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# A scenario file's text -> scenario::load.
adrcsm_fuzzer(fuzz_scenario adrcsm_scenario)
# g, h, g_dot and parameters -> sim::ExpressionPlant, constructed and evaluated.
adrcsm_fuzzer(fuzz_expression adrcsm_sim)
# --set, --grid and --vary arguments -> scenario::apply_override, scenario::load, sweep::run.
adrcsm_fuzzer(fuzz_overrides adrcsm_sweep tomlplusplus::tomlplusplus)

# --grid and --vary arguments -> sweep::parse_grid, sweep::parse_vary, sweep::count_runs, and
# tune's --free, --objective, --constraint and --statistic -> tune/spec.hpp, with the
# invariants of what they accept checked.
adrcsm_fuzzer(fuzz_sweep_spec adrcsm_tune)

# A law, its parameters, T, d and s0 -> run::analyse (adrcsm band), with its promises checked.
adrcsm_fuzzer(fuzz_band adrcsm_run)

add_custom_target(adrcsm_fuzzers DEPENDS fuzz_scenario fuzz_expression fuzz_overrides fuzz_band
                                         fuzz_sweep_spec)
