# The optimizers on synthetic generic problems; the optim layer alone.
tstune_test(tuner_test LAYER optim)
# The central-difference probe set.
tstune_test(probe_set_test LAYER optim)
# The cubic RBF interpolant of the surrogate island.
tstune_test(cubic_rbf_test LAYER optim)
