# The MEX functions (docs/matlab.md), built for GNU Octave with `mkoctfile --mex` into
# BUILD/matlab/; the same sources build in MATLAB with `mex`.
find_program(ADRCSM_MKOCTFILE mkoctfile REQUIRED)
set(ADRCSM_MEX_DIR ${CMAKE_BINARY_DIR}/matlab)
set(mex_out ${ADRCSM_MEX_DIR}/adrcsm_controller.mex)
add_custom_command(OUTPUT ${mex_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ADRCSM_MEX_DIR}
  COMMAND ${ADRCSM_MKOCTFILE} --mex -o ${mex_out} -I${PROJECT_SOURCE_DIR}/include
          ${CMAKE_CURRENT_SOURCE_DIR}/adrcsm_controller.c $<TARGET_FILE:adrcsm_c> -lm
  DEPENDS adrcsm_controller.c adrcsm_c ${PROJECT_SOURCE_DIR}/include/adrcsm/adrcsm.h
  COMMENT "mkoctfile --mex adrcsm_controller.c" VERBATIM)
add_custom_target(adrcsm_mex ALL DEPENDS ${mex_out})
