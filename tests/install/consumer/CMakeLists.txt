# A project that uses an installed tstune: find_package(tstune), link tstune::sim only.
cmake_minimum_required(VERSION 3.22)
project(tstune_consumer LANGUAGES CXX)
find_package(tstune 0.1 REQUIRED)
add_executable(paper_run paper_run.cc)
target_link_libraries(paper_run PRIVATE tstune::sim)
