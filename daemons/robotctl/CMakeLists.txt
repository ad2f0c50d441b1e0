# The robot-side control library: the robot model (urdfdom loader, kinematics), the kinematic
# controller (damped least-squares IK) and the stabilizer (DCM feedback, foot force control):
# C++17 behind the C API of kin_model.h, kinctl.h and stabilizer.h, for simd's
# ODE plant, a real-robot bridge, the renderer and the tests. Only the C headers are public.
# GLOBAL: the static library passes them on to its consumers in other folders (simd, the tests,
# ismpc-render).
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET GLOBAL urdfdom)
pkg_check_modules(EIGEN3 REQUIRED IMPORTED_TARGET GLOBAL eigen3)
# urdfdom's parser header includes tinyxml, which we also use to read the joints' file order
# (urdfdom keeps a link's child joints in alphabetical order).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET GLOBAL tinyxml)

add_library(ismpc_robotctl STATIC
  kin_model.cpp
  kinctl.cpp
  foot_force.cpp
  dcm_feedback.cpp
  stabilizer.cpp
)
target_include_directories(ismpc_robotctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ismpc_robotctl PRIVATE cxx_std_17)
set_target_properties(ismpc_robotctl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismpc_robotctl PRIVATE PkgConfig::URDFDOM PkgConfig::EIGEN3 PkgConfig::TINYXML)
