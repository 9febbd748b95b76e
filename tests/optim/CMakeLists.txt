# The tuner: synthetic optimum, admissible evaluations, reproducibility, resume, bad configs.
tstune_test(tuner_test)
