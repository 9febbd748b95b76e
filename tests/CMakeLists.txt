find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room; each links the library and GoogleTest's main.
function(tstune_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE tstune::core GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TSTUNE_BINARY="$<TARGET_FILE:tstune>")
  add_dependencies(${name} tstune)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

tstune_test(sig_power_test)
tstune_test(waveform_test)
tstune_test(small_ldlt_test)
tstune_test(arm_model_test)
tstune_test(controller_test)
tstune_test(observer_test)
tstune_test(simulator_test)
tstune_test(metrics_test)
tstune_test(cli_test)

# The arm model is checked against an independent rigid-body library.
find_package(orocos_kdl REQUIRED)
target_include_directories(arm_model_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(arm_model_test PRIVATE ${orocos_kdl_LIBRARIES})

# check, compare and report, end to end (xmllint checks the JUnit file is well-formed).
tstune_test(gate_test)

# The tuner: synthetic optimum, admissible evaluations, reproducibility, resume, bad configs.
tstune_test(tuner_test)
# The committed tuned gains must keep beating the paper's (configs/tuned/).
tstune_test(tuned_gains_test)
