# The daemons and what they share, one folder each:
#   common/    ismpc_common: the plumbing the daemons and the tools share (C99 + POSIX)
#   ismpcd/    the gait generator daemon (C99)
#   robotctl/  ismpc_robotctl: robot model, kinematic controller, stabilizer (C++17 behind C)
#   simd/      the simulated robot (LIP plant in C99, ODE plant in C++17)
# The daemons are installed to bin/ (see the top README, "Installing").
add_subdirectory(common)
add_subdirectory(ismpcd)
add_subdirectory(robotctl)
add_subdirectory(simd)
