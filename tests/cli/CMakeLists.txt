# check, compare, report and simulate, end to end (xmllint checks the JUnit file is well-formed).
tstune_test(cli_test)
tstune_test(gate_test)
tstune_test(hostile_input_test)
tstune_test(tune_command_test)
tstune_test(urdf_arm_test)
