# Runs the scenario with the command, then the C test against its traces (c_api_test.c).
include(${CMAKE_CURRENT_LIST_DIR}/../support/steps.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
step(${CLI} run ${SCENARIO} -o ${WORK_DIR} --no-figures --quiet)
step(${TEST} ${WORK_DIR})
