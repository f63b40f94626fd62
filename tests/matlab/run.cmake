# The .mat outputs (docs/matlab.md): `adrcsm run --format csv,mat` on a single-channel and a
# multi-channel scenario, checked by mat_matches_csv.m in GNU Octave; `--format mat` alone
# writes .mat files and no CSV; a bad --format is refused with its message; `adrcsm sweep
# --format csv,mat` (grid and draws on the joint pair) checked by sweep_mat_matches_csv.m.
include(${CMAKE_CURRENT_LIST_DIR}/../support/steps.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
set(short --set simulation.duration=1.5 --set metrics.steady_window=0.5)
step(${CLI} run ${SCENARIOS}/table2-sine.toml -o ${WORK_DIR}/t2 --format csv,mat --no-figures
     --quiet ${short})
step(${CLI} run ${SCENARIOS}/table4-joints-crl-brl.toml -o ${WORK_DIR}/joints --format mat,csv
     --no-figures --quiet ${short} --set "metrics.window=[0.5, 1.5]" --decimate 3)
foreach(dir t2 joints)
  step(${OCTAVE} --quiet --no-window-system --eval
       "addpath('${CMAKE_CURRENT_LIST_DIR}'), mat_matches_csv('${WORK_DIR}/${dir}')")  # a ; would split the CMake list
endforeach()

step(${CLI} run ${SCENARIOS}/table2-sine.toml -o ${WORK_DIR}/mat-only --format mat --quiet
     ${short})
file(GLOB csvs ${WORK_DIR}/mat-only/trace-*.csv)
file(GLOB mats ${WORK_DIR}/mat-only/trace-*.mat)
list(LENGTH mats n_mats)
if(csvs OR NOT n_mats EQUAL 5)
  message(FATAL_ERROR "--format mat: CSVs ${csvs}, ${n_mats} .mat files (expected none, 5)")
endif()

execute_process(COMMAND ${CLI} run ${SCENARIOS}/table2-sine.toml -o ${WORK_DIR}/bad
                --format csv,xlsx RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err STREQUAL "run: --format csv,xlsx: expected csv, mat or csv,mat\n")
  message(FATAL_ERROR "--format csv,xlsx: exit ${rc}, \"${err}\"")
endif()

step(${CLI} sweep ${SCENARIOS}/table4-joints-crl-brl.toml -o ${WORK_DIR}/sweep --format csv,mat
     --grid controller.BRL.law.epsilon=20:40:3 --vary "sensor.y_dot.noise=uniform(0,0.01)"
     --samples 2 --no-figures --quiet ${short} --set "metrics.window=[0.5, 1.5]")
step(${OCTAVE} --quiet --no-window-system --eval
     "addpath('${CMAKE_CURRENT_LIST_DIR}'), sweep_mat_matches_csv('${WORK_DIR}/sweep')")
execute_process(COMMAND ${CLI} sweep ${SCENARIOS}/table2-sine.toml -o ${WORK_DIR}/sweep-bad
                --grid controller.BRL.law.epsilon=20:40:3 --format mat RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err STREQUAL
   "sweep: --format mat: sweep.csv is always written; csv,mat adds sweep.mat\n")
  message(FATAL_ERROR "sweep --format mat: exit ${rc}, \"${err}\"")
endif()
