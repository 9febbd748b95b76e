# check, compare, report and simulate, end to end (xmllint checks the JUnit file is well-formed).
tstune_test(cli_test)
tstune_test(gate_test)
tstune_test(hostile_input_test)
tstune_test(tune_command_test)
tstune_test(urdf_arm_test)
# tstune under mpirun (docs/scaling.md): when built with MPI and mpirun is there.
if(TSTUNE_MPI)
  if(NOT MPIEXEC_EXECUTABLE)
    message(FATAL_ERROR "TSTUNE_MPI is on but mpirun was not found (apt-get install openmpi-bin)")
  endif()
  tstune_test(mpi_test)
endif()
