# check, compare, report and simulate, end to end (xmllint checks the JUnit file is well-formed).
tstune_test(cli_test RUNS_BINARY)
tstune_test(gate_test RUNS_BINARY)
tstune_test(hostile_input_test RUNS_BINARY)
tstune_test(tune_command_test RUNS_BINARY)
tstune_test(urdf_arm_test RUNS_BINARY)
# The run directory's lock, a unit of the command line's library.
tstune_test(run_lock_test LAYER cli)
# tstune under mpirun (docs/scaling.md): when built with MPI and mpirun is there.
if(TSTUNE_MPI)
  if(NOT MPIEXEC_EXECUTABLE)
    message(FATAL_ERROR "TSTUNE_MPI is on but mpirun was not found (apt-get install openmpi-bin)")
  endif()
  tstune_test(mpi_test RUNS_BINARY)
endif()
