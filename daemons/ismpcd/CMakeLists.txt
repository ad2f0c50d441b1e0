# ismpcd: the gait generator daemon (C99; links the library, daemons/common and liblcm only).
add_library(ismpcd_core STATIC ismpcd_input.c ismpcd_plan.c)
target_include_directories(ismpcd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ismpcd_core PUBLIC ismpc ismpc_lcmtypes)

add_executable(ismpcd ismpcd.c)
target_compile_definitions(ismpcd PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(ismpcd ismpcd_core ismpc_common)
install(TARGETS ismpcd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
