# The robot model (urdfdom loader, kinematics) and the kinematic controller (damped least-squares
# IK): C++17 behind the C API of daemons/kinctl/kin_model.h and kinctl.h, for simd's ODE plant,
# the controller daemon and the tests. Only the C headers are public.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(EIGEN3 REQUIRED IMPORTED_TARGET eigen3)
# urdfdom's parser header includes tinyxml, which we also use to read the joints' file order
# (urdfdom keeps a link's child joints in alphabetical order).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

add_library(ismpc_kinctl STATIC
  daemons/kinctl/kin_model.cpp
  daemons/kinctl/kinctl.cpp
  daemons/kinctl/foot_force.cpp
  daemons/kinctl/dcm_feedback.cpp
  daemons/kinctl/stabilizer.cpp
)
target_include_directories(ismpc_kinctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemons/kinctl)
target_compile_features(ismpc_kinctl PRIVATE cxx_std_17)
set_target_properties(ismpc_kinctl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ismpc_kinctl PRIVATE PkgConfig::URDFDOM PkgConfig::EIGEN3 PkgConfig::TINYXML)
