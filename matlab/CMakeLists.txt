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

# adrcsm_simulate links the simulator: a CMake module library with Octave's headers and
# libraries (mkoctfile -p INCFLAGS / OCTAVE_LIBS), named as mkoctfile names a MEX file.
execute_process(COMMAND ${ADRCSM_MKOCTFILE} -p INCFLAGS OUTPUT_VARIABLE octave_incflags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
separate_arguments(octave_incflags UNIX_COMMAND "${octave_incflags}")
list(TRANSFORM octave_incflags REPLACE "^-I" "")
execute_process(COMMAND ${ADRCSM_MKOCTFILE} -p OCTLIBDIR OUTPUT_VARIABLE octave_libdir
                OUTPUT_STRIP_TRAILING_WHITESPACE)
find_library(ADRCSM_OCTINTERP octinterp PATHS ${octave_libdir} NO_DEFAULT_PATH REQUIRED)
add_library(adrcsm_simulate_mex MODULE adrcsm_simulate.cpp)
target_include_directories(adrcsm_simulate_mex SYSTEM PRIVATE ${octave_incflags})
target_include_directories(adrcsm_simulate_mex PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(adrcsm_simulate_mex PRIVATE adrcsm_run tomlplusplus::tomlplusplus
                      ${ADRCSM_OCTINTERP} adrcsm_warnings)
target_link_options(adrcsm_simulate_mex PRIVATE -Wl,-Bsymbolic)
set_target_properties(adrcsm_simulate_mex PROPERTIES PREFIX "" SUFFIX ".mex"
                      OUTPUT_NAME adrcsm_simulate LIBRARY_OUTPUT_DIRECTORY ${ADRCSM_MEX_DIR})
add_dependencies(adrcsm_mex adrcsm_simulate_mex)
