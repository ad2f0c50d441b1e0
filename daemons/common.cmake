# daemons/common: what the daemons and the tools share, one idea a module:
#   ismpc_channels   channel names and the --channel-prefix rules
#   ismpc_clock      monotonic and wall clocks, timespec deadlines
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
set(ISMPC_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models" CACHE PATH "Default robot models folder")
add_library(ismpc_common STATIC
  daemons/common/ismpc_channels.c
  daemons/common/ismpc_clock.c
  daemons/common/ismpc_file.c
  daemons/common/ismpc_lcm_open.c
  daemons/common/ismpc_number.c
  daemons/common/ismpc_qp_file.c
  daemons/common/ismpc_realtime.c
  daemons/common/ismpc_robot_conf.c
  daemons/common/ismpc_seq_gap.c
  daemons/common/ismpc_signals.c)
target_include_directories(ismpc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemons/common)
# PUBLIC: the headers use POSIX types (struct timespec)
target_compile_definitions(ismpc_common PUBLIC _POSIX_C_SOURCE=200809L)
target_compile_definitions(ismpc_common PRIVATE ISMPC_MODELS_DIR="${ISMPC_MODELS_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(ismpc_common PUBLIC ismpc PkgConfig::LCM Threads::Threads)
