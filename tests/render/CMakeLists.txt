# ismpc-render's tests (this folder), when the tool is built (tools/render/CMakeLists.txt):
#   render      the renderer on known poses (Check): the pose from a state, pictures not blank
#               with the robot where its shapes project, a reference picture within a tolerance,
#               determinism, the PNG writer's failure paths, NAO and HRP-4 when their models exist
#   render_cli  the tool on logs written by render_make_log: snapshots, composites, the same PNG
#               twice, a LIP-plant log (no joints) with --no-robot, its pictures not blank
#               (render_png_check), and bad input (missing channels, model, output path, a LIP
#               log without --no-robot): exit 2, no files
#   render_live the tool on a running simulation (--live), against the same pictures from its log,
#               and --live with nothing running (tests/render/test_render_live.sh)
# All pin the software rasteriser (llvmpipe, one thread) so that pictures are reproducible.
if(TARGET ismpc_render)
  set(render_test_env "GALLIUM_DRIVER=llvmpipe;LP_NUM_THREADS=1")
  if(ISMPC_SANITIZE)
    # OSMesa's own per-context leak (see the file); everything else is still reported
    list(APPEND render_test_env
         "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()

  add_executable(test_render test_render.c)
  target_link_libraries(test_render ismpc_render PkgConfig::CHECK)
  target_compile_definitions(test_render PRIVATE _POSIX_C_SOURCE=200809L
                             RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}"
                             ISMPC_MODELS="${PROJECT_SOURCE_DIR}/models")
  set_target_properties(test_render PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME render COMMAND test_render WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(render PROPERTIES ENVIRONMENT "${render_test_env}" TIMEOUT 300
                       LABELS render)

  add_executable(render_make_log make_log.c)
  target_link_libraries(render_make_log ismpc_common ismpc_robotctl ismpc_lcmtypes m)
  set_target_properties(render_make_log PROPERTIES LINKER_LANGUAGE CXX)
  add_executable(render_png_check png_check.c)
  target_link_libraries(render_png_check PkgConfig::ISMPC_LIBPNG)
  add_test(NAME render_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_render_cli.sh
                   $<TARGET_FILE:ismpc-render> $<TARGET_FILE:render_make_log>
                   ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:render_png_check>
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(render_cli PROPERTIES ENVIRONMENT "${render_test_env}" TIMEOUT 300
                       LABELS render)

  # render_live: --live on a running simulation (ismpcd + simd, ODE HRP-4) inside netns-run, its
  # pictures against those of the recorded log; RUN_SERIAL like the daemon tests
  if(TARGET ismpcd AND TARGET simd AND TARGET ismpc-cmd)
    math(EXPR t "120 * ${dt_timeout_scale}")
    add_test(NAME render_live
             COMMAND ${PROJECT_SOURCE_DIR}/tools/netns-run
                     ${CMAKE_CURRENT_SOURCE_DIR}/test_render_live.sh
                     --out ${dt_out}/render_live ${dt_common}
                     --render $<TARGET_FILE:ismpc-render> --png-check $<TARGET_FILE:render_png_check>
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(render_live PROPERTIES
                         ENVIRONMENT "ISMPC_LCM_PORT=7850;${render_test_env}" SKIP_RETURN_CODE 77
                         TIMEOUT ${t} LABELS "render;daemons;sim_ode" RUN_SERIAL ON)
  endif()
endif()
