tstune_test(waveform_test LAYER sim)
tstune_test(small_ldlt_test LAYER sim)
tstune_test(metrics_test LAYER sim)
tstune_test(simulator_test)
