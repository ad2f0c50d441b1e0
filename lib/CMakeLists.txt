# The library: plain C99, libm only (lib/README.md). Installed: libismpc.a and the public headers
# (include/ismpc/; lib/ismpc.h includes the rest); the *_internal.h headers and the arena stay out.
add_library(ismpc STATIC
  ismpc_status.c
  ismpc_internal.c
  ismpc_arena.c
  ismpc_params.c
  ismpc_lip.c
  ismpc_qp.c
  ismpc_qp_kkt.c
  ismpc_qps_expand.c
  ismpc_qps_shift.c
  ismpc_qps.c
  ismpc_timeline.c
  ismpc_mpc.c
  ismpc_mpc_build.c
  ismpc_mpc_standard.c
  ismpc_mpc_feasible.c
  ismpc_mpc_warm.c
  ismpc_mpc_fallback.c
  ismpc_feasibility.c
  ismpc_scenario.c
  ismpc_runner.c
  ismpc_swing.c
  ismpc_footsteps.c
  ismpc_gait.c
)
# The structured solver's kernels (triangular products and rotations over rows of its factor)
# are loops over a few hundred doubles: GCC's -O2 cost model ("very cheap") leaves them scalar.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(ismpc_qps.c ismpc_qps_shift.c PROPERTIES COMPILE_OPTIONS
    "-ftree-vectorize;-fvect-cost-model=dynamic")
endif()
target_include_directories(ismpc PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ismpc>)
target_compile_definitions(ismpc PRIVATE ISMPC_BUILDING_LIB)
set_target_properties(ismpc PROPERTIES C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismpc PUBLIC m)

set(ismpc_public_headers
  ismpc.h
  ismpc_export.h
  ismpc_status.h
  ismpc_params.h
  ismpc_lip.h
  ismpc_timeline.h
  ismpc_qp.h
  ismpc_qps.h
  ismpc_mpc.h
  ismpc_feasibility.h
  ismpc_scenario.h
  ismpc_runner.h
  ismpc_swing.h
  ismpc_footsteps.h
  ismpc_gait.h
)
install(TARGETS ismpc ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${ismpc_public_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ismpc)
