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
