# Units of the io layer (config, tuning config, json reader, scenario sets).
