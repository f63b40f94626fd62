# Runs the scenario with the command, then the C test against its traces (c_api_test.c).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CLI} run ${SCENARIO} -o ${WORK_DIR} --no-figures --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "adrcsm run ${SCENARIO} failed: ${rc}")
endif()
execute_process(COMMAND ${TEST} ${WORK_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "c_api_test failed: ${rc}")
endif()
