# adrcsm_report: figures of simulation traces, drawn by the gnuplot executable at run time.
if(NOT TARGET fmt::fmt)
  find_package(fmt REQUIRED)
endif()

add_library(adrcsm_report STATIC figure_support.cpp figure_support.hpp figures.cpp figures.hpp
            envelope.cpp envelope.hpp process.cpp process.hpp trace_figures.cpp)
target_compile_features(adrcsm_report PUBLIC cxx_std_20)
# Consumers include "report/figures.hpp".
target_include_directories(adrcsm_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(adrcsm_report PRIVATE fmt::fmt)
if(TARGET adrcsm_warnings)
  target_link_libraries(adrcsm_report PRIVATE adrcsm_warnings)
endif()
