# Runs the C API's scenario with the command, then in Octave with the built MEX functions
# controller_matches_the_simulator.m (adrcsm_controller) and simulate_matches_the_files.m
# (adrcsm_simulate).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CLI} run ${SCENARIO} -o ${WORK_DIR} --no-figures --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "adrcsm run ${SCENARIO} failed: ${rc}")
endif()
# A ; would split the CMake list: the Octave statements are separated by commas.
execute_process(COMMAND ${OCTAVE} --quiet --no-window-system --eval
  "addpath('${MEX_DIR}'), addpath('${CMAKE_CURRENT_LIST_DIR}'), controller_matches_the_simulator('${WORK_DIR}')"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "controller_matches_the_simulator failed: ${rc}")
endif()
execute_process(COMMAND ${OCTAVE} --quiet --no-window-system --eval
  "addpath('${MEX_DIR}'), addpath('${CMAKE_CURRENT_LIST_DIR}'), simulate_matches_the_files('${SCENARIO}', '${WORK_DIR}')"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate_matches_the_files failed: ${rc}")
endif()
