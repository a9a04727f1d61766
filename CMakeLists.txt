cmake_minimum_required(VERSION 3.22)
project(mpcbench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(MPC_WERROR "Treat warnings as errors" OFF)
option(MPC_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
# A rebuild after a branch switch or in a second checkout recompiles only what
# changed when ccache is installed (the Makefile sets CCACHE_BASEDIR, so
# checkouts in other folders share the cache).
find_program(MPC_CCACHE ccache)
if(MPC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${MPC_CCACHE}")
endif()

add_compile_options(-Wall -Wextra)
if(MPC_WERROR)
  add_compile_options(-Werror)
endif()
# Sanitizer builds (make test-asan, make fuzz) instrument every target of the
# suite; MuJoCo, Ipopt and the C++ runtime come from Debian uninstrumented.
set(MPC_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize=, e.g. address,undefined")
option(MPC_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(MPC_SANITIZE)
  # No recovery: a UBSan finding ends the process, so the test that hit it fails.
  add_compile_options(-fsanitize=${MPC_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MPC_SANITIZE})
  # GCC 12's sanitizer instrumentation makes -Wmaybe-uninitialized misfire
  # inside libstdc++ (std::regex, std::function); the Release build keeps it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(MPC_FUZZ)
  # libFuzzer's coverage feedback from the whole suite, not just the targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MPC_NATIVE)
  # Without AVX-512: GCC 12 reports false maybe-uninitialized warnings inside
  # Eigen's AVX-512 kernels, and the 7x7 and 14x14 blocks here gain nothing from it.
  add_compile_options(-march=native -mno-avx512f)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2.2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# mpcbench render: an OpenGL context without a display for MuJoCo's renderer
# (which loads OpenGL itself at run time; libmujoco links no GL).
find_package(OpenGL REQUIRED COMPONENTS EGL)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# The dependency order is harness (app -> loop) -> solvers -> problems, one
# library each; tests/layering_test.py checks that the includes point the same
# way.
file(GLOB PROBLEM_SOURCES CONFIGURE_DEPENDS problems/*.cpp problems/costs/*.cpp
  problems/constraints/*.cpp)
add_library(mpc_problems STATIC ${PROBLEM_SOURCES})
target_include_directories(mpc_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpc_problems PUBLIC Eigen3::Eigen mujoco::mujoco nlohmann_json::nlohmann_json)

file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS solvers/*.cpp)
add_library(mpc_solvers STATIC ${SOLVER_SOURCES})
target_link_libraries(mpc_solvers PUBLIC mpc_problems nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::IPOPT)

# The closed-loop library: plant, controller, tasks, metrics, calibration,
# the loops and the settings they take.
file(GLOB LOOP_SOURCES CONFIGURE_DEPENDS harness/loop/*.cpp harness/loop/tasks/*.cpp)
add_library(mpc_loop STATIC ${LOOP_SOURCES})
target_link_libraries(mpc_loop PUBLIC mpc_solvers)
target_compile_definitions(mpc_loop PUBLIC
  MPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" MPC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The commit and dirty state of the sources as built, for harness/loop/build_info.cpp:
# recorded on every build (a custom target is always out of date), so a stale
# binary cannot claim the current HEAD; the header changes, and
# build_info.cpp recompiles, only when the state does.
set(GIT_STATE_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/git_state.h)
add_custom_target(git_state
  COMMAND ${CMAKE_COMMAND} -DMPC_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DMPC_OUTPUT=${GIT_STATE_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_state.cmake
  BYPRODUCTS ${GIT_STATE_HEADER}
  VERBATIM)
add_dependencies(mpc_loop git_state)
target_include_directories(mpc_loop PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The mpcbench application: reading configs, the commands, result files, rendering.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS harness/app/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/harness/app/main.cpp)
add_library(mpc_app STATIC ${APP_SOURCES})
target_link_libraries(mpc_app PUBLIC mpc_loop PRIVATE OpenGL::EGL)

add_executable(mpcbench harness/app/main.cpp)
target_link_libraries(mpcbench PRIVATE mpc_app CLI11::CLI11)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS harness/bench/*.cpp)
add_executable(microbench ${BENCH_SOURCES})
target_link_libraries(microbench PRIVATE mpc_app benchmark::benchmark)

# What the fuzz targets feed the loaders; the unit tests replay the committed
# corpora through it (tests/fuzz/inputs.h).
add_library(mpc_fuzz_inputs STATIC tests/fuzz/inputs.cpp)
target_link_libraries(mpc_fuzz_inputs PUBLIC mpc_app)
if(MPC_FUZZ)
  # One target per tests/fuzz/NAME_fuzz.cpp (make fuzz runs each).
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/*_fuzz.cpp)
  foreach(source ${FUZZ_SOURCES})
    get_filename_component(target ${source} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" target ${target})
    add_executable(fuzz_${target} ${source})
    target_link_libraries(fuzz_${target} PRIVATE mpc_fuzz_inputs)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

enable_testing()
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
add_executable(unit_tests ${TEST_SOURCES})
target_link_libraries(unit_tests PRIVATE mpc_app mpc_fuzz_inputs GTest::gtest
  GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(unit_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DISCOVERY_TIMEOUT 60)
target_compile_definitions(unit_tests PRIVATE MPCBENCH_EXE="$<TARGET_FILE:mpcbench>"
  MPC_CMAKE_COMMAND="${CMAKE_COMMAND}")
add_dependencies(unit_tests mpcbench)

# No heap allocation per control cycle: a binary of its own, counting every
# allocation (tests/allocation); Eigen's malloc calls are wrapped to count.
add_executable(allocation_test tests/allocation/allocation_test.cpp)
target_link_libraries(allocation_test PRIVATE mpc_app GTest::gtest GTest::gtest_main)
target_link_options(allocation_test PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
gtest_discover_tests(allocation_test WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DISCOVERY_TIMEOUT 60)

# The regression gate must be able to fail: one AGD iteration with a tiny step
# has to trip it, naming the metric.
add_test(NAME Gate.FailsOnADegradedSolver
  COMMAND sh -c "! /usr/bin/python3 harness/orchestration gate --mpcbench $<TARGET_FILE:mpcbench> --override agd:solver.budget.iterations=1 --override agd:solver.params.alpha=1e-4 > ${CMAKE_CURRENT_BINARY_DIR}/gate-degraded.log 2>&1 && grep -q 'FAIL circle-agd tracking_error_mm.rms' ${CMAKE_CURRENT_BINARY_DIR}/gate-degraded.log"
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

# The Python fuzz loop replays its targets' corpora, the gate and sweep files'
# (make fuzz runs the loop itself).
add_test(NAME FuzzCorpus.EveryGateAndSweepInputLoadsOrIsRejectedInOneLine
  COMMAND /usr/bin/python3 tests/fuzz/file_fuzz.py --seconds 0
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

# plots/report.py's verdicts (quality, cost per iteration) on synthetic metrics.
add_test(NAME Report.Verdicts COMMAND /usr/bin/python3 tests/report_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# harness/orchestration's result files (kind, schema, atomic writes), the
# reproduce job list's sweep lines, and no solver, term or family names kept
# in Python (against this build's `mpcbench list --json`).
add_test(NAME Results.KindSchemaJobsAndNoNameLists COMMAND /usr/bin/python3 tests/results_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Results.KindSchemaJobsAndNoNameLists PROPERTIES
  ENVIRONMENT MPCBENCH=$<TARGET_FILE:mpcbench>)
# The rooms depend only downward (C++ includes, the figures' imports).
add_test(NAME Layering.IncludesAndImportsPointDownward COMMAND /usr/bin/python3 tests/layering_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# Python alone (Results asks mpcbench for its list, covered in C++ by Cli.ListJson*):
# make test-asan leaves them out.
set_tests_properties(Report.Verdicts FuzzCorpus.EveryGateAndSweepInputLoadsOrIsRejectedInOneLine
  Results.KindSchemaJobsAndNoNameLists Layering.IncludesAndImportsPointDownward
  PROPERTIES LABELS python)

# harness/orchestration sweep: the grid and zip expansions, bad sweep files, and a tiny
# real sweep through GNU parallel and harness/orchestration/run_job.sh.
add_test(NAME Sweep.ExpandsRunsAndCollects COMMAND /usr/bin/python3 tests/sweep_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Sweep.ExpandsRunsAndCollects PROPERTIES
  ENVIRONMENT MPCBENCH=$<TARGET_FILE:mpcbench>)

# harness/orchestration tune (the rule, bad tuning files, a tiny tuning twice) and the
# frontier study end to end on a tiny grid through plots/frontier.py.
add_test(NAME Tune.ChoosesByItsRuleDeterministically COMMAND /usr/bin/python3 tests/tune_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME Frontier.TinyStudyEndToEnd COMMAND /usr/bin/python3 tests/frontier_test.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Tune.ChoosesByItsRuleDeterministically Frontier.TinyStudyEndToEnd
  PROPERTIES ENVIRONMENT MPCBENCH=$<TARGET_FILE:mpcbench>)
# Faults survived: a sweep killed with SIGKILL midway and rerun, writes that
# fail (ulimit -f); ~20 s.
add_test(NAME Faults.KilledRunsResumeAndFailedWritesLeaveNoFile
  COMMAND /usr/bin/python3 tests/faults_test.py WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Faults.KilledRunsResumeAndFailedWritesLeaveNoFile PROPERTIES
  ENVIRONMENT MPCBENCH=$<TARGET_FILE:mpcbench>)
