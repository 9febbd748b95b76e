cmake_minimum_required(VERSION 3.22)
project(tstune VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(TSTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer and UBSan on everything, aborting on the first report (.ci/run runs the
# suite this way too).
option(TSTUNE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(TSTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and over-allocates by hand
  # (Eigen/src/Core/util/Memory.h); pagmo2's library, built without ASan, then frees such
  # a block with plain free() (pagmo::cmaes copies its Eigen members in our code and
  # destroys them in its own). ASan's malloc does return 16-byte-aligned blocks on x86-64.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
# The Python module (python/) is a shared object that links the static layer libraries:
# they are compiled position-independent, and without semantic interposition, so that
# calls inside them are bound and inlined as in the executables' own code (PIE).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
option(TSTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs (when Google Benchmark is found)" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(NLopt 2.7 CONFIG REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(pagmo 2.18 CONFIG REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
# URDF files (the serial-chain model); urdfdom brings console_bridge and urdfdom_headers.
find_package(urdfdom REQUIRED)
# Google Highway: portable SIMD with run-time dispatch, for the lane-batched code.
find_package(hwy REQUIRED)
# tinyxml, urdfdom's own XML parser: tstune checks a URDF's numbers with it first.
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)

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
set(content "// Generated at build time.\n#include \"cli/build_info.h\"\nnamespace tstune {\nconst char* BuildRevision() { return \"${revision}\"; }\n}  // namespace tstune\n")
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

# One library per layer, each linking only what it needs, so that a wrong include fails
# to link (docs/reference.md, "Design and layout"):
#   model    arm models, serial chains from URDF, friction, faults       Eigen, urdfdom
#   control  gains, the sliding-mode law, the observer                   model
#   sim      scenarios, time signals, the simulator, trajectories, metrics control
#   parallel batches of simulation jobs on threads or MPI ranks           sim, OpenMP, MPI
#   optim    the generic problem, the tuner, the evaluation store        NLopt, pagmo2, Ceres
#   tuning   parameter space and the tuning cost over scenarios          sim, optim, parallel
#   io       configs, serialization (JSON), history files, outputs      tuning, JSON
# Public headers are include/tstune/<layer>/; headers under src/ are the layers' own.
function(tstune_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(tstune_${layer} ${ARG_SOURCES})
  add_library(tstune::${layer} ALIAS tstune_${layer})
  set_target_properties(tstune_${layer} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME tstune_${layer})
  target_include_directories(tstune_${layer}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(tstune_${layer} PUBLIC cxx_std_17)
  target_compile_options(tstune_${layer} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(tstune_${layer} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

tstune_library(model
  SOURCES src/model/arm_model.cc src/model/two_link_arm.cc src/model/friction.cc src/model/actuator_faults.cc
          src/model/serial_chain.cc src/model/urdf_chain.cc src/model/urdf_precheck.cc src/model/chain_arm.cc
          src/model/chain_arm_description.cc src/model/two_link_lanes.cc src/model/chain_lanes.cc
          src/model/lane_math.cc
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model ${TINYXML_LIBRARY} hwy::hwy hwy::hwy_contrib)
target_include_directories(tstune_model SYSTEM PRIVATE ${TINYXML_INCLUDE_DIR})
# The lane-batched code (issue 26): Highway compiles it once per SIMD target, and no
# multiply-add is fused that the code does not name, so that its results are the same
# on every target with FMA (docs/performance.md, "vector math for the batched engine").
target_include_directories(tstune_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(src/model/two_link_lanes.cc src/model/chain_lanes.cc src/model/lane_math.cc PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
# Lets tests forbid heap allocation inside the step loop (a bool check in Eigen's malloc
# path only); every layer that uses Eigen sees it, so all agree on Eigen's code.
target_compile_definitions(tstune_model PUBLIC EIGEN_RUNTIME_NO_MALLOC)
tstune_library(control
  SOURCES src/control/law.cc src/control/gains.cc src/control/controller.cc src/control/surface_law_lanes.cc
  PUBLIC tstune::model
  PRIVATE hwy::hwy hwy::hwy_contrib)
target_include_directories(tstune_control PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(src/control/surface_law_lanes.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
tstune_library(sim
  SOURCES src/sim/waveform.cc src/sim/waveform_sampler.cc src/sim/scenario.cc src/sim/simulator.cc src/sim/simulation_2.cc src/sim/simulation_3.cc
          src/sim/simulation_6.cc src/sim/simulation_7.cc src/sim/simulation_dynamic.cc src/sim/lane_simulation.cc
          src/sim/trajectory.cc src/sim/metrics.cc src/sim/smooth_metrics.cc src/sim/simulation_case.cc
          src/sim/simulation_engine.cc
  PUBLIC tstune::control tstune::model)
# MPI (docs/scaling.md): on when an MPI library is found, unless switched off.
find_package(MPI COMPONENTS CXX QUIET)
option(TSTUNE_MPI "Run tuning campaigns across MPI ranks (needs an MPI library: libopenmpi-dev)" ${MPI_CXX_FOUND})
if(TSTUNE_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "TSTUNE_MPI is on but no MPI library was found (apt-get install libopenmpi-dev openmpi-bin)")
endif()
message(STATUS "tstune: MPI ${TSTUNE_MPI}")
if(TSTUNE_MPI)
  set(TSTUNE_MPI_SOURCES src/parallel/mpi_world.cc src/parallel/mpi_dispatcher.cc)
  set(TSTUNE_MPI_LIBRARY MPI::MPI_CXX)
else()
  set(TSTUNE_MPI_SOURCES src/parallel/mpi_absent.cc)
  set(TSTUNE_MPI_LIBRARY "")
endif()
tstune_library(parallel
  SOURCES src/parallel/thread_dispatcher.cc src/parallel/job_groups.cc src/parallel/metrics_wire.cc ${TSTUNE_MPI_SOURCES}
  PUBLIC tstune::sim
  PRIVATE OpenMP::OpenMP_CXX Threads::Threads ${TSTUNE_MPI_LIBRARY})
tstune_library(optim
  SOURCES src/optim/problem.cc src/optim/record.cc src/optim/algorithms.cc src/optim/evaluator.cc
          src/optim/global_stage.cc src/optim/screening_stage.cc src/optim/polish_stage.cc src/optim/nlopt_island.cc src/optim/pagmo_problem.cc src/optim/pagmo_island.cc
          src/optim/cubic_rbf.cc src/optim/surrogate_island.cc
          src/optim/local_evaluations.cc src/optim/multipliers.cc
          src/optim/local_residuals.cc src/optim/local_stage.cc src/optim/tuner.cc
  PUBLIC Eigen3::Eigen
  PRIVATE NLopt::nlopt Ceres::ceres Pagmo::pagmo Threads::Threads)
tstune_library(tuning
  SOURCES src/tuning/parameter_space.cc src/tuning/tuning_cost.cc
  PUBLIC tstune::sim tstune::optim tstune::parallel)
tstune_library(io
  SOURCES src/io/json_reader.cc src/io/json_text.cc src/io/gains_json.cc src/io/scenario_json.cc
          src/io/scenario_set.cc src/io/config.cc src/io/tuning_config.cc src/io/arm_json.cc src/io/file_digest.cc
          src/io/serialization.cc src/io/history_file.cc src/io/tuner_report.cc
  PUBLIC tstune::tuning tstune::sim nlohmann_json::nlohmann_json)

# The command line: its commands and plumbing (run directories and their lock, atomic
# files, trajectory CSV, the build's revision) in a library of its own, not installed,
# that sees only the installed headers and its own (src/cli/); main.cc on top.
add_library(tstune_cli STATIC
  ${TSTUNE_BUILD_INFO_SOURCE}
  src/cli/simulate_command.cc
  src/cli/allocator_policy.cc
  src/cli/cli_common.cc
  src/cli/tune_command.cc
  src/cli/progress.cc
  src/cli/report.cc
  src/cli/check_command.cc
  src/cli/compare_command.cc
  src/cli/compare_laws_command.cc
  src/cli/gnuplot.cc
  src/cli/laws_report.cc
  src/cli/model_command.cc
  src/cli/ranks.cc
  src/cli/run_directory.cc
  src/cli/run_lock.cc
  src/cli/atomic_file.cc
  src/cli/trajectory_io.cc)
add_library(tstune::cli ALIAS tstune_cli)
add_dependencies(tstune_cli tstune_build_info)
target_link_libraries(tstune_cli PUBLIC tstune::io CLI11::CLI11 OpenMP::OpenMP_CXX)
# src/ for "cli/..." only: the layers' own headers stay theirs (a check keeps it so).
target_include_directories(tstune_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(tstune_cli PUBLIC TSTUNE_VERSION="${PROJECT_VERSION}")
target_compile_options(tstune_cli PRIVATE -Wall -Wextra -Wpedantic)
add_executable(tstune src/cli/main.cc)
target_link_libraries(tstune PRIVATE tstune::cli)
target_compile_options(tstune PRIVATE -Wall -Wextra -Wpedantic)

# Installed: the command, the layer libraries, their public headers, and a package
# config, so that another CMake project can find_package(tstune) and link tstune::sim.
set(TSTUNE_LAYERS model control sim parallel optim tuning io)
set(TSTUNE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tstune)
install(TARGETS tstune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer IN LISTS TSTUNE_LAYERS)
  install(TARGETS tstune_${layer} EXPORT tstuneTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
install(DIRECTORY include/tstune DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tstuneTargets NAMESPACE tstune:: DESTINATION ${TSTUNE_CMAKE_DIR})
# The package config's template, kept here (the top level holds no cmake/ folder).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/tstuneConfig.cmake.in [=[
# find_package(tstune): imported targets tstune::model, tstune::control, tstune::sim,
# tstune::optim, tstune::tuning and tstune::io (static libraries).
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
# Public dependency of the io library (configs, gains files and histories are JSON).
find_dependency(nlohmann_json 3.10)
# Private dependency of the static model library (URDF parsing), needed on its link line.
find_dependency(urdfdom)
# Private dependency of the static model library (the lane-batched code's SIMD).
find_dependency(hwy)
# Private dependencies of the static optim and tuning libraries, needed on their link line.
find_dependency(NLopt 2.7 CONFIG)
find_dependency(Ceres 2.1)
find_dependency(pagmo 2.18 CONFIG)
find_dependency(OpenMP)
find_dependency(Threads)
# Private dependency of the static parallel library when built with MPI.
if(@TSTUNE_MPI@)
  find_dependency(MPI COMPONENTS CXX)
endif()
include("${CMAKE_CURRENT_LIST_DIR}/tstuneTargets.cmake")
check_required_components(tstune)
]=])
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/tstuneConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tstuneConfig.cmake
                              INSTALL_DESTINATION ${TSTUNE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tstuneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tstuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tstuneConfigVersion.cmake
        DESTINATION ${TSTUNE_CMAKE_DIR})

if(TSTUNE_BUILD_TESTS)
  enable_testing()  # before python/, whose tests are declared there
endif()
# The Python module (docs/python.md): on when pybind11 and the Python headers are found,
# unless switched off. Before tests/, whose install test imports it from the install.
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(TSTUNE_PYTHON_DEFAULT ON)
else()
  set(TSTUNE_PYTHON_DEFAULT OFF)
endif()
option(TSTUNE_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ${TSTUNE_PYTHON_DEFAULT})
message(STATUS "tstune: Python module ${TSTUNE_PYTHON}")
if(TSTUNE_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "TSTUNE_PYTHON is on but Python 3's headers or pybind11 were not found "
                        "(apt-get install python3-dev pybind11-dev python3-numpy)")
  endif()
  # Where `cmake --install` puts the module, relative to the prefix: the directory the
  # interpreter reads under a prefix (lib/python3.X/site-packages; Debian's python3 reads
  # lib/python3.X/dist-packages, so /usr/local/lib/python3.11/dist-packages for the default).
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sysconfig; d = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': ''}).lstrip('/'); print(d.replace('site-packages', 'dist-packages') if 'deb_system' in sysconfig.get_scheme_names() else d)"
    OUTPUT_VARIABLE TSTUNE_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TSTUNE_PYTHON_INSTALL_DIR "${TSTUNE_PYTHON_SITE}" CACHE STRING
      "Where the Python module installs, relative to the prefix")
  # The directory of the built module: PYTHONPATH for tests and for using it from the build.
  set(TSTUNE_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
  add_subdirectory(python)
endif()

if(TSTUNE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
option(TSTUNE_BUILD_EXAMPLES "Build the C++ API examples (examples/)" ON)
if(TSTUNE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TSTUNE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tests/bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built (libbenchmark-dev)")
  endif()
endif()
