# The tests (tests/README.md), added by the top CMakeLists.txt when ISMPC_TESTS is on. Every test
# runs in the build root (WORKING_DIRECTORY ${PROJECT_BINARY_DIR}), where the binaries are.
#   here        the Check unit tests (tests/test_<module>.c), ismpcd's input checks, the robot
#               configuration reader, the robot-side control library, the HTML report and the
#               command-line tools and scripts
#   daemons/    ismpcd, simd and the LCM tools over LCM (label daemons)
#   models/     the robot models (label models)
#   sim/        the closed-loop scenario tests (label sim)
#   render/     ismpc-render (label render), when it is built
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

set(ISMPC_UNIT_TESTS qp qps params lip mpc feasibility scenario paper_sims alloc swing footsteps gait)
foreach(t ${ISMPC_UNIT_TESTS})
  add_executable(test_${t} test_${t}.c ismpc_test_util.c)
  if(t STREQUAL alloc)
    target_sources(test_${t} PRIVATE alloc_counter.c)
  endif()
  target_link_libraries(test_${t} ismpc_toolsupport PkgConfig::CHECK)
  target_compile_definitions(test_${t} PRIVATE ISMPC_SCENARIO_DIR="${ISMPC_SCENARIO_DIR}")
  add_test(NAME ${t} COMMAND test_${t} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
endforeach()
# ismpcd's input checks (no LCM traffic: the message structs only).
add_executable(test_ismpcd_input test_ismpcd_input.c ismpc_test_util.c)
target_link_libraries(test_ismpcd_input ismpcd_core ismpc_toolsupport PkgConfig::CHECK)
target_compile_definitions(test_ismpcd_input PRIVATE ISMPC_SCENARIO_DIR="${ISMPC_SCENARIO_DIR}")
add_test(NAME ismpcd_input COMMAND test_ismpcd_input WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
# The robot configuration reader of daemons/common and the shipped models/<robot>/ files.
add_executable(test_robot_conf test_robot_conf.c ismpc_test_util.c)
target_link_libraries(test_robot_conf ismpc_common ismpc_toolsupport PkgConfig::CHECK)
target_compile_definitions(test_robot_conf PRIVATE _POSIX_C_SOURCE=200809L
                           ISMPC_TEST_MODELS="${PROJECT_SOURCE_DIR}/models")
add_test(NAME robot_conf COMMAND test_robot_conf WORKING_DIRECTORY ${PROJECT_BINARY_DIR})

# The robot-side control library (daemons/robotctl), through its C API: hand-written
# URDF fixtures in tests/data/robotctl/ and the shipped models in models/ (ISMPC_SOURCE_DIR).
if(TARGET ismpc_robotctl)
  add_executable(test_robotctl test_robotctl.c alloc_counter.c)
  target_link_libraries(test_robotctl ismpc_robotctl PkgConfig::CHECK m)
  # the library is C++: link with the C++ driver (libstdc++)
  set_target_properties(test_robotctl PROPERTIES LINKER_LANGUAGE CXX)
  target_compile_definitions(test_robotctl PRIVATE
    _POSIX_C_SOURCE=200809L ISMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROBOTCTL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/robotctl")
  add_test(NAME robotctl COMMAND test_robotctl WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(robotctl PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
endif()

# What the tests over LCM pass their drivers (tests/daemons/lib.sh reads the options), for
# tests/daemons/ and tests/render/ (render_live):
#   dt_out            <build>/daemon-tests: one folder of artefacts a test
#   dt_common         the binaries, the venv's Python, the generated Python types, the source tree
#   dt_timeout_scale  x20 in the sanitizer build, as the drivers' waits
set(dt_out ${PROJECT_BINARY_DIR}/daemon-tests)
set(dt_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
set(dt_common
  --ismpcd $<TARGET_FILE:ismpcd> --simd $<TARGET_FILE:simd> --cmd $<TARGET_FILE:ismpc-cmd>
  --replay $<TARGET_FILE:ismpc-replay> --record $<TARGET_FILE:ismpc-record> --python ${dt_python} --types ${ISMPC_LCMGEN}/python
  --src ${PROJECT_SOURCE_DIR})
set(dt_timeout_scale 1)
if(ISMPC_SANITIZE)
  set(dt_timeout_scale 20)
endif()

add_subdirectory(daemons)
add_subdirectory(models)
add_subdirectory(sim)
add_subdirectory(render)

# The HTML report (tools/ismpc_report.py, `make report`): tests/test_report.sh builds a small fake build tree (a passing closed-loop run,
# one without result.json and a partial log, a result.json that is not JSON, a push test whose
# pushed run is stale, two offline runs, a daemon test, a LastTest.log) and checks the page: every
# scenario named and marked right, every image it references there, clear messages, exit 2 when
# the report cannot be written. No LCM traffic (it writes its tiny logs with the generated Python
# types), so no network namespace.
add_test(NAME report
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_report.sh
                 ${PROJECT_SOURCE_DIR}/.venv/bin/python
                 ${PROJECT_SOURCE_DIR}/tools/ismpc_report.py ${ISMPC_LCMGEN}/python
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
# ismpc-render of this build draws the snapshots: the renderer's environment (tests/render/CMakeLists.txt:
# llvmpipe pinned; under the sanitizers, OSMesa's own leaks suppressed, quietly)
set_tests_properties(report PROPERTIES TIMEOUT 300 LABELS report
                     ENVIRONMENT "GALLIUM_DRIVER=llvmpipe;LP_NUM_THREADS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/render/lsan.supp:print_suppressions=0")

# The command-line tools on shipped fixtures and on bad input.
add_test(NAME tools_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_tools.sh
         $<TARGET_FILE:ismpc-plan> $<TARGET_FILE:ismpc-qpsolve> ${ISMPC_SCENARIO_DIR}
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(tools_cli PROPERTIES TIMEOUT 600)
# The offline plot script (tools/ismpc_plot_plan.py) on small synthetic runs.
add_test(NAME plot_plan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.sh
         ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/ismpc_plot_plan.py
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(plot_plan PROPERTIES TIMEOUT 300)
# make test's ctest wrapper: a skipped test fails the run unless allowed
add_test(NAME run_ctest_skips COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_run_ctest.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/run_ctest.sh ${PROJECT_BINARY_DIR}/run-ctest-test
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
# the library sketch of lib/README.md compiles and walks (release build: the sanitizer build's
# library needs the sanitizer runtime)
if(NOT ISMPC_SANITIZE)
  add_test(NAME readme_sketch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_sketch.sh
           ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR}/lib/README.md ${PROJECT_SOURCE_DIR}/lib
           $<TARGET_FILE:ismpc> ${PROJECT_BINARY_DIR}/readme-sketch)
endif()
# ismpc-qpsolve on the QP fixtures: answers, and one line naming the fault for each bad file.
add_test(NAME qpsolve_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_qpsolve.sh
         $<TARGET_FILE:ismpc-qpsolve> ${CMAKE_CURRENT_SOURCE_DIR}/data/qp
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(qpsolve_cli PROPERTIES TIMEOUT 60)
