# Needs find_package(GTest) and include(GoogleTest) in the parent; gnuplot on PATH at run time.
adrcsm_src_test(figures_test adrcsm_report)
# Output folders published whole; OutputFile's errors.
adrcsm_src_test(output_dir_test adrcsm_writers)
adrcsm_src_test(writers_test adrcsm_writers)
