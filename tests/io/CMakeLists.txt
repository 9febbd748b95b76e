# Units of the io layer (config, tuning config, json reader, scenario sets).
tstune_test(json_text_test LAYER io)
