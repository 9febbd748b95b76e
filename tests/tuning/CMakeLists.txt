# The parameter space: round trip, log scale, clamping, admissible gains.
tstune_test(parameter_space_test LAYER tuning)
# The tuning cost: penalties, finite normalisers, history records, the tuner on it.
tstune_test(tuning_cost_test)
# The committed tuned gains must keep beating the paper's (configs/tuned/).
tstune_test(tuned_gains_test)
