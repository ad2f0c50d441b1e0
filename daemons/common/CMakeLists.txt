# daemons/common: what the daemons and the tools share, one idea a module:
#   ismpc_channels   channel names and the --channel-prefix rules
#   ismpc_clock      monotonic and wall clocks, timespec deadlines
#   ismpc_errmsg     the error message into a caller's buffer (char *err, size_t errlen)
#   ismpc_file       whole text files read into memory
#   ismpc_lcm_open   lcm_create() with the multicast-route hint
#   ismpc_number     numbers from option and file values
#   ismpc_realtime   SCHED_FIFO for the daemons' real-time mode
#   ismpc_qp_file    QP files (ismpc-qp 1): ismpcd --dump-qp writes them, the tools read them
#   ismpc_robot_conf the robot configuration reader (models/<robot>/*.conf); ISMPC_MODELS_DIR is
#                    where it looks by default (the source tree's models/; $ISMPC_MODELS_DIR or
#                    --models overrides it at run time)
#   ismpc_seq_gap    messages lost on the way: gaps in each publisher's seq
#   ismpc_signals    SIGINT/SIGTERM as a stop flag
# C99 + POSIX; the headers have extern "C" guards for simd's C++.
set(ISMPC_MODELS_DIR "${PROJECT_SOURCE_DIR}/models" CACHE PATH "Default robot models folder")
add_library(ismpc_common STATIC
  ismpc_channels.c
  ismpc_clock.c
  ismpc_errmsg.c
  ismpc_file.c
  ismpc_lcm_open.c
  ismpc_number.c
  ismpc_qp_file.c
  ismpc_realtime.c
  ismpc_robot_conf.c
  ismpc_seq_gap.c
  ismpc_signals.c)
target_include_directories(ismpc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PUBLIC: the headers use POSIX types (struct timespec)
target_compile_definitions(ismpc_common PUBLIC _POSIX_C_SOURCE=200809L)
target_compile_definitions(ismpc_common PRIVATE ISMPC_MODELS_DIR="${ISMPC_MODELS_DIR}")
target_link_libraries(ismpc_common PUBLIC ismpc PkgConfig::LCM Threads::Threads)
