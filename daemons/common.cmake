# daemons/common: what the daemons and the LCM tools share. The robot configuration reader
# (models/<robot>/*.conf) and real-time scheduling (ismpc_realtime); ISMPC_MODELS_DIR is where it looks by default (the source tree's
# models/; $ISMPC_MODELS_DIR or --models overrides it at run time).
set(ISMPC_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models" CACHE PATH "Default robot models folder")
add_library(ismpc_common STATIC daemons/common/ismpc_robot_conf.c daemons/common/ismpc_realtime.c)
target_include_directories(ismpc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemons/common)
target_compile_definitions(ismpc_common PRIVATE _POSIX_C_SOURCE=200809L
                           ISMPC_MODELS_DIR="${ISMPC_MODELS_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(ismpc_common PUBLIC ismpc Threads::Threads)
