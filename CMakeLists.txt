cmake_minimum_required(VERSION 3.18)
project(ismpc VERSION 0.1.0 LANGUAGES C CXX)

# Build options -------------------------------------------------------------------------------
option(ISMPC_WERROR "Treat warnings as errors (CI)" OFF)
option(ISMPC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ISMPC_TESTS "Build the Check unit tests" ON)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# C++17 only inside simd's physics and the kinematic controller (ODE, urdfdom, Eigen); lib/ and
# ismpcd stay C99.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(ISMPC_WARNINGS -Wall -Wextra -pedantic -Wshadow
    $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes> $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>)
if(ISMPC_WERROR)
  list(APPEND ISMPC_WARNINGS -Werror)
endif()
add_compile_options(${ISMPC_WARNINGS})
if(ISMPC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

# Library: plain C99, libm only ---------------------------------------------------------------
set(ISMPC_LIB_SOURCES
  lib/ismpc_status.c
  lib/ismpc_internal.c
  lib/ismpc_arena.c
  lib/ismpc_params.c
  lib/ismpc_lip.c
  lib/ismpc_qp.c
  lib/ismpc_qp_kkt.c
  lib/ismpc_qps_expand.c
  lib/ismpc_qps_shift.c
  lib/ismpc_qps.c
  lib/ismpc_timeline.c
  lib/ismpc_mpc.c
  lib/ismpc_mpc_build.c
  lib/ismpc_mpc_standard.c
  lib/ismpc_mpc_feasible.c
  lib/ismpc_mpc_warm.c
  lib/ismpc_mpc_fallback.c
  lib/ismpc_feasibility.c
  lib/ismpc_scenario.c
  lib/ismpc_runner.c
  lib/ismpc_swing.c
  lib/ismpc_footsteps.c
  lib/ismpc_gait.c
)
add_library(ismpc STATIC ${ISMPC_LIB_SOURCES})
# The structured solver's kernels (triangular products and rotations over rows of its factor)
# are loops over a few hundred doubles: GCC's -O2 cost model ("very cheap") leaves them scalar.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(lib/ismpc_qps.c lib/ismpc_qps_shift.c PROPERTIES COMPILE_OPTIONS
    "-ftree-vectorize;-fvect-cost-model=dynamic")
endif()
target_include_directories(ismpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_compile_definitions(ismpc PRIVATE ISMPC_BUILDING_LIB)
set_target_properties(ismpc PROPERTIES C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismpc PUBLIC m)

# The plumbing the daemons and the tools share (daemons/common/) ------------------------------
include(daemons/common.cmake)

# Tools ---------------------------------------------------------------------------------------
add_library(ismpc_toolsupport STATIC tools/ismpc_qp_check.c tools/ismpc_stats.c tools/ismpc_array.c)
target_include_directories(ismpc_toolsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_compile_definitions(ismpc_toolsupport PUBLIC _POSIX_C_SOURCE=200809L)
target_link_libraries(ismpc_toolsupport PUBLIC ismpc_common)

add_executable(ismpc-qpsolve tools/ismpc_qpsolve.c)
target_link_libraries(ismpc-qpsolve ismpc_toolsupport)

add_executable(ismpc-plan tools/ismpc_plan.c)
target_link_libraries(ismpc-plan ismpc_toolsupport)
target_compile_definitions(ismpc-plan PRIVATE ISMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(ismpc-bench tools/ismpc_bench.c)
target_link_libraries(ismpc-bench ismpc_toolsupport)
target_compile_definitions(ismpc-bench PRIVATE ISMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The shipped scenarios: the paper's simulations and the robots' walks (tools/README.md), which
# the tests, the demo and ismpc-bench run
set(ISMPC_SCENARIO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tools/scenarios)

# LCM types, daemons and the LCM tools ---------------------------------------------------------
include(lcmtypes/lcmtypes.cmake)
foreach(part daemons/ismpcd.cmake daemons/robotctl.cmake daemons/simd.cmake tools/lcmtools.cmake
             tools/render.cmake)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part})
    include(${part})
  endif()
endforeach()

# Tests ---------------------------------------------------------------------------------------
if(ISMPC_TESTS)
  enable_testing()
  pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
  set(ISMPC_UNIT_TESTS qp qps params lip mpc feasibility scenario paper_sims alloc swing footsteps gait)
  foreach(t ${ISMPC_UNIT_TESTS})
    add_executable(test_${t} tests/test_${t}.c tests/ismpc_test_util.c)
    if(t STREQUAL alloc)
      target_sources(test_${t} PRIVATE tests/alloc_counter.c)
    endif()
    target_link_libraries(test_${t} ismpc_toolsupport PkgConfig::CHECK)
    target_compile_definitions(test_${t} PRIVATE ISMPC_SCENARIO_DIR="${ISMPC_SCENARIO_DIR}")
    add_test(NAME ${t} COMMAND test_${t})
    set_tests_properties(${t} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
  endforeach()
  # ismpcd's input checks (no LCM traffic: the message structs only).
  add_executable(test_ismpcd_input tests/test_ismpcd_input.c tests/ismpc_test_util.c)
  target_link_libraries(test_ismpcd_input ismpcd_core ismpc_toolsupport PkgConfig::CHECK)
  target_compile_definitions(test_ismpcd_input PRIVATE ISMPC_SCENARIO_DIR="${ISMPC_SCENARIO_DIR}")
  add_test(NAME ismpcd_input COMMAND test_ismpcd_input)
  # The robot configuration reader of daemons/common and the shipped models/<robot>/ files.
  add_executable(test_robot_conf tests/test_robot_conf.c tests/ismpc_test_util.c)
  target_link_libraries(test_robot_conf ismpc_common ismpc_toolsupport PkgConfig::CHECK)
  target_compile_definitions(test_robot_conf PRIVATE _POSIX_C_SOURCE=200809L
                             ISMPC_TEST_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
  add_test(NAME robot_conf COMMAND test_robot_conf)
  include(tests/daemons.cmake)
  foreach(part tests/models.cmake tests/robotctl.cmake tests/sim.cmake tests/render.cmake
               tests/report.cmake)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part})
      include(${part})
    endif()
  endforeach()
  # The command-line tools on shipped fixtures and on bad input.
  add_test(NAME tools_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_tools.sh
           $<TARGET_FILE:ismpc-plan> $<TARGET_FILE:ismpc-qpsolve> ${ISMPC_SCENARIO_DIR})
  set_tests_properties(tools_cli PROPERTIES TIMEOUT 600)
  # The offline plot script (tools/ismpc_plot_plan.py) on small synthetic runs.
  add_test(NAME plot_plan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_plot.sh
           ${CMAKE_CURRENT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/tools/ismpc_plot_plan.py)
  set_tests_properties(plot_plan PROPERTIES TIMEOUT 300)
  # make test's ctest wrapper: a skipped test fails the run unless allowed
  add_test(NAME run_ctest_skips COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_run_ctest.sh
           ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_ctest.sh ${CMAKE_CURRENT_BINARY_DIR}/run-ctest-test)
  # ismpc-qpsolve on the QP fixtures: answers, and one line naming the fault for each bad file.
  add_test(NAME qpsolve_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_qpsolve.sh
           $<TARGET_FILE:ismpc-qpsolve> ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/qp)
  set_tests_properties(qpsolve_cli PROPERTIES TIMEOUT 60)
endif()
