find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per unit; each links the layer it tests (LAYER, default io: all of
# them) and GoogleTest's main. Tests of a layer's internals include headers under src/.
function(tstune_test name)
  cmake_parse_arguments(ARG "" "LAYER" "" ${ARGN})
  if(NOT ARG_LAYER)
    set(ARG_LAYER io)
  endif()
  add_executable(${name} ${name}.cc ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE tstune::${ARG_LAYER} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TSTUNE_BINARY="$<TARGET_FILE:tstune>")
  add_dependencies(${name} tstune)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

tstune_test(sig_power_test LAYER control)
tstune_test(waveform_test LAYER sim)
tstune_test(small_ldlt_test LAYER sim)
tstune_test(arm_model_test LAYER model)
tstune_test(controller_test LAYER control)
tstune_test(observer_test LAYER control)
tstune_test(simulator_test)
tstune_test(metrics_test LAYER sim)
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
