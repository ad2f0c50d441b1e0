# The HTML report (tools/ismpc_report.py, `make report`), included from the ISMPC_TESTS block of
# CMakeLists.txt: tests/test_report.sh builds a small fake build tree (a passing closed-loop run,
# one without result.json and a partial log, a result.json that is not JSON, a push test whose
# pushed run is stale, two offline runs, a daemon test, a LastTest.log) and checks the page: every
# scenario named and marked right, every image it references there, clear messages, exit 2 when
# the report cannot be written. No LCM traffic (it writes its tiny logs with the generated Python
# types), so no network namespace.
add_test(NAME report
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/.venv/bin/python
                 ${CMAKE_CURRENT_SOURCE_DIR}/tools/ismpc_report.py ${ISMPC_LCMGEN}/python)
# ismpc-render of this build draws the snapshots: the renderer's environment (tests/render.cmake:
# llvmpipe pinned; under the sanitizers, OSMesa's own leaks suppressed, quietly)
set_tests_properties(report PROPERTIES TIMEOUT 300 LABELS report
                     ENVIRONMENT "GALLIUM_DRIVER=llvmpipe;LP_NUM_THREADS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tests/render/lsan.supp:print_suppressions=0")
