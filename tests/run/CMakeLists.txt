# The runner library (src/run).
adrcsm_src_test(sweep_parallel_test adrcsm_run)
adrcsm_src_test(sweep_stats_test adrcsm_run)
adrcsm_src_test(sweep_spec_test adrcsm_run)
adrcsm_src_test(runner_test adrcsm_run)

if(ADRCSM_WITH_MPI)
  add_executable(mpi_failure_driver mpi_failure_driver.cpp)
  target_link_libraries(mpi_failure_driver PRIVATE adrcsm_run)
  target_include_directories(mpi_failure_driver PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # A failing rank ends every rank (no hang) with a non-zero exit status and its error.
  add_test(NAME run_all_mpi_rank_failure
    COMMAND sh -c "\"$0\" -n 2 --oversubscribe \"$1\" 2>&1; echo \"exit status $?\""
      ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mpi_failure_driver>)
  set_tests_properties(run_all_mpi_rank_failure PROPERTIES TIMEOUT 60
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    PASS_REGULAR_EXPRESSION
      "rank 1: run 1 failed: std::bad_alloc; stopping every rank.*exit status [1-9]")
endif()
adrcsm_src_test(band_study_test adrcsm_run)
target_compile_definitions(band_study_test PRIVATE
  ADRCSM_TEST_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios/paper")
adrcsm_src_test(reaching_time_test adrcsm_run)
adrcsm_src_test(tune_spec_test adrcsm_tune)
adrcsm_src_test(reaching_continuity_test adrcsm_run)
