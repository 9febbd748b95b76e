# Units of the io layer, one file per unit.
tstune_test(config_test LAYER io)
tstune_test(tuning_config_test LAYER io)
tstune_test(json_reader_test LAYER io)
tstune_test(json_text_test LAYER io)
tstune_test(scenario_set_test LAYER io)
tstune_test(config_fuzz_test LAYER io)
tstune_test(urdf_config_test LAYER io)
# Every bundled config converges with its own gains.
tstune_test(bundled_configs_test LAYER io)
tstune_test(serialization_test LAYER io)
tstune_test(tuner_report_test LAYER io)
# history.jsonl: round trip, torn last line, resume, mismatch.
tstune_test(history_file_test LAYER io)
