adrcsm_src_test(joint_pair_test adrcsm_sim)

# The closed loop and metrics.
adrcsm_src_test(simulate_test adrcsm_sim)
adrcsm_src_test(metrics_test adrcsm_sim)
adrcsm_src_test(sampled_band_test adrcsm_sim)
adrcsm_src_test(any_controller_test adrcsm_sim)
adrcsm_src_test(instruments_test adrcsm_sim)
