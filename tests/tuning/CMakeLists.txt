# The committed tuned gains must keep beating the paper's (configs/tuned/).
tstune_test(tuned_gains_test)
