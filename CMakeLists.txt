cmake_minimum_required(VERSION 3.22)
project(tstune VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(TSTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TSTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt 2.7 CONFIG REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# The git revision, rewritten at every build (a configure-time value would go stale after a
# commit), and only when it changes, so that nothing rebuilds needlessly. Without git, or
# when this tree is not the checkout git sees (a tarball unpacked inside another
# repository), it is "unknown"; -DTSTUNE_REVISION=... names it by hand.
find_package(Git QUIET)
set(TSTUNE_REVISION "" CACHE STRING "Build revision to record when the source is not a git checkout")
set(TSTUNE_BUILD_INFO_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/write_build_info.cmake [=[
set(revision "${FIXED}")
if(revision STREQUAL "" AND GIT)
  execute_process(COMMAND "${GIT}" ls-files --error-unmatch CMakeLists.txt
                  WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE untracked OUTPUT_QUIET ERROR_QUIET)
  if(NOT untracked)
    execute_process(COMMAND "${GIT}" describe --always --abbrev=12
                    WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE revision
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    # Dirty means the code differs from the revision: outputs and docs do not count.
    execute_process(COMMAND "${GIT}" diff --quiet HEAD -- CMakeLists.txt src include
                    WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE code_changed ERROR_QUIET)
    if(code_changed AND NOT revision STREQUAL "")
      set(revision "${revision}-dirty")
    endif()
  endif()
endif()
if(revision STREQUAL "")
  set(revision "unknown")
endif()
set(content "// Generated at build time.\n#include \"tstune/build_info.h\"\nnamespace tstune {\nconst char* BuildRevision() { return \"${revision}\"; }\n}  // namespace tstune\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" previous)
endif()
if(NOT previous STREQUAL content)
  file(WRITE "${OUTPUT}" "${content}")
endif()
]=])
add_custom_target(tstune_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${TSTUNE_BUILD_INFO_SOURCE}
          -DGIT=${GIT_EXECUTABLE} -DFIXED=${TSTUNE_REVISION}
          -P ${CMAKE_CURRENT_BINARY_DIR}/write_build_info.cmake
  BYPRODUCTS ${TSTUNE_BUILD_INFO_SOURCE}
  COMMENT "Recording the git revision"
  VERBATIM)

add_library(tstune_core
  ${TSTUNE_BUILD_INFO_SOURCE}
  src/arm_model.cc
  src/two_link_arm.cc
  src/waveform.cc
  src/waveform_sampler.cc
  src/actuator_faults.cc
  src/friction.cc
  src/gains.cc
  src/controller.cc
  src/scenario.cc
  src/simulator.cc
  src/trajectory.cc
  src/metrics.cc
  src/json_reader.cc
  src/config.cc
  src/scenario_set.cc
  src/parameter_space.cc
  src/cost.cc
  src/tuning_config.cc
  src/history.cc
  src/tuner.cc
  src/atomic_file.cc
  src/trajectory_io.cc
)
add_library(tstune::core ALIAS tstune_core)
add_dependencies(tstune_core tstune_build_info)
target_include_directories(tstune_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(tstune_core PUBLIC cxx_std_17)
target_compile_definitions(tstune_core PUBLIC
  TSTUNE_VERSION="${PROJECT_VERSION}"
  # Lets tests forbid heap allocation inside the step loop (a bool check in Eigen's malloc path only).
  EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(tstune_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(tstune_core PUBLIC
  Eigen3::Eigen NLopt::nlopt Ceres::ceres OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)

add_executable(tstune
  src/cli/main.cc
  src/cli/simulate_command.cc
  src/cli/cli_common.cc
  src/cli/tune_command.cc
  src/cli/progress.cc
  src/cli/report.cc
  src/cli/check_command.cc
  src/cli/compare_command.cc
)
target_link_libraries(tstune PRIVATE tstune::core CLI11::CLI11)
target_include_directories(tstune PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(tstune PRIVATE -Wall -Wextra -Wpedantic)

if(TSTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TSTUNE_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
