find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per unit; each links the layer it tests (LAYER, default io: all of
# them; cli: the command line's library) and GoogleTest's main. Tests of a layer's
# internals include headers under src/. Only tests that run the tstune binary end to end
# (RUNS_BINARY) wait for it to be built.
function(tstune_test name)
  cmake_parse_arguments(ARG "RUNS_BINARY" "LAYER" "" ${ARGN})
  if(NOT ARG_LAYER)
    set(ARG_LAYER io)
  endif()
  add_executable(${name} ${name}.cc ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE tstune::${ARG_LAYER} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TSTUNE_SANITIZE)  # tests that cap the address space cannot run under ASan's shadow memory
    target_compile_definitions(${name} PRIVATE TSTUNE_SANITIZED=1)
  endif()
  if(ARG_RUNS_BINARY)
    target_compile_definitions(${name} PRIVATE TSTUNE_BINARY="$<TARGET_FILE:tstune>")
    add_dependencies(${name} tstune)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

# Tests live beside the layer they test, one file per unit; cli/ runs the binary end to end.
foreach(folder model control sim parallel optim tuning io cli install layering mutation docs)
  add_subdirectory(${folder})
endforeach()
