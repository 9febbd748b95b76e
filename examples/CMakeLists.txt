# The C++ API in use, built with the project (and by tests/install against an install).
add_executable(simulate_config simulate_config.cc)
target_link_libraries(simulate_config PRIVATE tstune::io)
add_executable(tune_config tune_config.cc)
target_link_libraries(tune_config PRIVATE tstune::io)
if(TSTUNE_BUILD_TESTS)
  add_test(NAME Examples.SimulateConfig COMMAND simulate_config configs/paper.json
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Examples.SimulateConfig PROPERTIES PASS_REGULAR_EXPRESSION "paper: completed, IAE 0.4641")
  add_test(NAME Examples.TuneConfig COMMAND tune_config configs/paper-sampled.json 30
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
