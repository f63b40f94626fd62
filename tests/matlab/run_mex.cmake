# Runs the C API's scenario with the command, then in Octave with the built MEX functions
# controller_matches_the_simulator.m (adrcsm_controller) and simulate_matches_the_files.m
# (adrcsm_simulate), and the inputs they refuse and their options:
# controller_refuses_bad_inputs.m and simulate_options_and_limits.m.
include(${CMAKE_CURRENT_LIST_DIR}/../support/steps.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
step(${CLI} run ${SCENARIO} -o ${WORK_DIR} --no-figures --quiet)
# A ; would split the CMake list: the Octave statements are separated by commas.
foreach(check "controller_matches_the_simulator('${WORK_DIR}')"
              "simulate_matches_the_files('${SCENARIO}', '${WORK_DIR}')"
              "controller_refuses_bad_inputs()"
              "simulate_options_and_limits('${SCENARIO}')")
  step(${OCTAVE} --quiet --no-window-system --eval
       "addpath('${MEX_DIR}'), addpath('${CMAKE_CURRENT_LIST_DIR}'), ${check}")
endforeach()
