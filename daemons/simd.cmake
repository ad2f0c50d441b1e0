# simd: the simulated robot (C99; the ODE plant of the next stage will be C++17 behind the same
# C plant interface, daemons/simd/simd_plant.h).
add_executable(simd
  daemons/simd/simd.c
  daemons/simd/simd_config.c
  daemons/simd/simd_timing.c
  daemons/simd/simd_plant.c
  daemons/simd/plant_lip.c
)
target_include_directories(simd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/daemons/simd)
target_compile_definitions(simd PRIVATE _POSIX_C_SOURCE=200809L SIMD_VERSION="${PROJECT_VERSION}")
target_link_libraries(simd ismpc ismpc_lcmtypes)
