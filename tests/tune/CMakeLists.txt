# adrcsm tune (src/tune): its parsers and the problem it solves.
adrcsm_src_test(tune_spec_test adrcsm_tune)
