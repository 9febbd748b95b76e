find_package(benchmark REQUIRED)
add_executable(simulator_bench simulator_bench.cc)
target_link_libraries(simulator_bench PRIVATE tstune::core benchmark::benchmark)
target_compile_definitions(simulator_bench PRIVATE TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
