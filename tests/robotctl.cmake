# The robot-side control library (daemons/robotctl), through its C API: hand-written
# URDF fixtures in tests/data/robotctl/ and the shipped models in models/ (ISMPC_SOURCE_DIR).
if(TARGET ismpc_robotctl)
  add_executable(test_robotctl tests/test_robotctl.c tests/alloc_counter.c)
  target_link_libraries(test_robotctl ismpc_robotctl PkgConfig::CHECK m)
  # the library is C++: link with the C++ driver (libstdc++)
  set_target_properties(test_robotctl PROPERTIES LINKER_LANGUAGE CXX)
  target_compile_definitions(test_robotctl PRIVATE
    _POSIX_C_SOURCE=200809L ISMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    ROBOTCTL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data/robotctl")
  add_test(NAME robotctl COMMAND test_robotctl)
  set_tests_properties(robotctl PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
endif()
