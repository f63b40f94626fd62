# adrcsm sweep (src/sweep): its parsers, statistics and parallel runs.
adrcsm_src_test(sweep_parallel_test adrcsm_sweep)
adrcsm_src_test(sweep_stats_test adrcsm_sweep)
adrcsm_src_test(sweep_spec_test adrcsm_sweep)

if(ADRCSM_WITH_MPI)
  add_executable(mpi_failure_driver mpi_failure_driver.cpp)
  target_link_libraries(mpi_failure_driver PRIVATE adrcsm_sweep)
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
