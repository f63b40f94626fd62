# The runner library (src/run): runs, reaching times, bands, the reproduction.
adrcsm_src_test(runner_test adrcsm_run)
adrcsm_src_test(band_study_test adrcsm_run)
target_compile_definitions(band_study_test PRIVATE
  ADRCSM_TEST_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios/paper")
adrcsm_src_test(reaching_time_test adrcsm_run)
adrcsm_src_test(reaching_continuity_test adrcsm_run)
adrcsm_src_test(linear_plants_test adrcsm_run)
