# The robot-side control library: the robot model (urdfdom loader, kinematics), the kinematic
# controller (damped least-squares IK) and the stabilizer (DCM feedback, foot force control):
# C++17 behind the C API of daemons/robotctl/kin_model.h, kinctl.h and stabilizer.h, for simd's
# ODE plant, a real-robot bridge, the renderer and the tests. Only the C headers are public.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(EIGEN3 REQUIRED IMPORTED_TARGET eigen3)
# urdfdom's parser header includes tinyxml, which we also use to read the joints' file order
# (urdfdom keeps a link's child joints in alphabetical order).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

add_library(ismpc_robotctl STATIC
  daemons/robotctl/kin_model.cpp
  daemons/robotctl/kinctl.cpp
  daemons/robotctl/foot_force.cpp
  daemons/robotctl/dcm_feedback.cpp
  daemons/robotctl/stabilizer.cpp
)
target_include_directories(ismpc_robotctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemons/robotctl)
target_compile_features(ismpc_robotctl PRIVATE cxx_std_17)
set_target_properties(ismpc_robotctl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismpc_robotctl PRIVATE PkgConfig::URDFDOM PkgConfig::EIGEN3 PkgConfig::TINYXML)
