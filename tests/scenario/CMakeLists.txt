# Scenario files: the reader, overrides and factories.
adrcsm_src_test(scenario_test adrcsm_scenario)
adrcsm_src_test(bandwidth_test adrcsm_scenario)

# The key tables of docs/scenarios.md are the generated ones.
adrcsm_src_test(schema_docs_test adrcsm_scenario)
target_compile_definitions(schema_docs_test PRIVATE ADRCSM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
                           ADRCSM_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")

# Sampling sanity warnings.
adrcsm_src_test(sanity_test adrcsm_scenario adrcsm_test_cli)

# The nesting limit, and --set keys read as TOML reads dotted keys.
adrcsm_src_test(nesting_test adrcsm_scenario tomlplusplus::tomlplusplus)
target_compile_definitions(nesting_test PRIVATE ADRCSM_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")

# Every plant model of sim::AllPlants: its keys, defaults, a misspelt key and its plant.
adrcsm_src_test(plants_test adrcsm_scenario)
