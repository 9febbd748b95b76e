add_executable(simulator_bench simulator_bench.cc)
target_link_libraries(simulator_bench PRIVATE tstune::io benchmark::benchmark)
target_include_directories(simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(simulator_bench PRIVATE TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Tuning-cost throughput, 1 and 2 threads: build/tests/bench/cost_bench
add_executable(cost_bench cost_bench.cc)
target_link_libraries(cost_bench PRIVATE tstune::io benchmark::benchmark)
target_include_directories(cost_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(cost_bench PRIVATE TSTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
