# The Python module: the package adrcsm (python/adrcsm/) with its extension adrcsm._core, built
# into BUILD/python/adrcsm/ so that PYTHONPATH=BUILD/python imports it; docs/python.md.
# Debian's python3 carries the numpy and pybind11 of Debian's packages: it is the default.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(ADRCSM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(adrcsm_python MODULE NO_EXTRAS src/module.cpp src/simulate.cpp)
set_target_properties(adrcsm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${ADRCSM_PYTHON_DIR}/adrcsm)
target_link_libraries(adrcsm_python PRIVATE adrcsm_tune tomlplusplus::tomlplusplus adrcsm_warnings)
configure_file(adrcsm/__init__.py ${ADRCSM_PYTHON_DIR}/adrcsm/__init__.py COPYONLY)

# Installed into a Python environment by `cmake --install BUILD --component python --prefix
# VENV`: the relative site-packages path of a venv of this Python (lib/pythonX.Y/site-packages).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sysconfig; scheme = 'venv' if 'venv' in sysconfig.get_scheme_names() else 'posix_prefix'; print(sysconfig.get_path('platlib', scheme, {'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE ADRCSM_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ADRCSM_PYTHON_INSTALL_DIR ${ADRCSM_PYTHON_SITE} CACHE STRING
    "Where `cmake --install --component python` puts the package, relative to the prefix")
install(TARGETS adrcsm_python LIBRARY DESTINATION ${ADRCSM_PYTHON_INSTALL_DIR}/adrcsm
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES adrcsm/__init__.py DESTINATION ${ADRCSM_PYTHON_INSTALL_DIR}/adrcsm
        COMPONENT python EXCLUDE_FROM_ALL)

if(ADRCSM_BUILD_TESTS)
  # One CTest test a pytest file, run against the built package.
  file(GLOB ADRCSM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${ADRCSM_PYTHON_TESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES LABELS python ENVIRONMENT
      "PYTHONPATH=${ADRCSM_PYTHON_DIR};ADRCSM_CLI=$<TARGET_FILE:adrcsm_cli>;ADRCSM_SOURCE_DIR=${CMAKE_SOURCE_DIR};ADRCSM_BUILD_DIR=${CMAKE_BINARY_DIR};ADRCSM_PYTHON=${Python_EXECUTABLE};ADRCSM_CMAKE=${CMAKE_COMMAND}")
  endforeach()
endif()
