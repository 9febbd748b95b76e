# The optimizers on synthetic generic problems; the optim layer alone.
tstune_test(tuner_test LAYER optim)
# history.jsonl: round trip, torn last line, resume, mismatch.
tstune_test(history_test LAYER optim)
# The central-difference probe set.
tstune_test(probe_set_test LAYER optim)
# The tune command end to end (runs the binary): reproducibility, kill and resume,
# replay, bad tuning configs; and seeded scenario sets.
tstune_test(tune_command_test)
