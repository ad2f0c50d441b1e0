# simd: the simulated robot. The daemon and the LIP plant are C99; the ODE plant is C++17 (ODE,
# and the robot model and kinematic controller of daemons/robotctl/) behind the same C plant
# interface, simd_plant.h, so the executable links as C++.
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_executable(simd
  simd.c
  simd_config.c
  simd_timing.c
  simd_plant.c
  plant_lip.c
  plant_ode.cpp
  ode_setup.cpp
  ode_robot.cpp
  ode_contact.cpp
  ode_targets.cpp
)
target_include_directories(simd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# ISMPC_SOURCE_DIR: the default models (models/<robot>/) of the ODE plant
target_compile_definitions(simd PRIVATE _POSIX_C_SOURCE=200809L SIMD_VERSION="${PROJECT_VERSION}"
                           ISMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_features(simd PRIVATE cxx_std_17)
set_target_properties(simd PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(simd ismpc ismpc_common ismpc_lcmtypes ismpc_robotctl PkgConfig::ODE)
install(TARGETS simd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
