# The API reference (Doxygen), where Debian's doxygen is installed: the target api_reference and
# the test of the same name, which fails on any undocumented public name of the core.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "doxygen not found: no api_reference target (apt-get install doxygen libjs-mathjax)")
  return()
endif()
set(ADRCSM_API_DIR ${CMAKE_BINARY_DIR}/api)
set(ADRCSM_MATHJAX_DIR /usr/share/javascript/mathjax)
configure_file(Doxyfile.in ${CMAKE_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(api_reference COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/Doxyfile
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  COMMENT "API reference in ${ADRCSM_API_DIR}/html" VERBATIM)
if(ADRCSM_BUILD_TESTS)
  add_test(NAME api_reference COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/Doxyfile
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(api_reference PROPERTIES LABELS docs)
endif()
