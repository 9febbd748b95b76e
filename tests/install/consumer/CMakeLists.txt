# A project that uses an installed tstune: find_package(tstune); one program links
# tstune::sim only, the other tunes through tstune::io (examples/tune_config.cc).
cmake_minimum_required(VERSION 3.22)
project(tstune_consumer LANGUAGES CXX)
find_package(tstune 0.1 REQUIRED)
add_executable(paper_run paper_run.cc)
target_link_libraries(paper_run PRIVATE tstune::sim)
add_executable(tune_config ${EXAMPLES_DIR}/tune_config.cc)
target_link_libraries(tune_config PRIVATE tstune::io)
