# The robot model and the kinematic controller (daemons/kinctl), through their C API: hand-written
# URDF fixtures in tests/data/kinctl/ and the shipped models in models/ (ISMPC_SOURCE_DIR).
if(TARGET ismpc_kinctl)
  add_executable(test_kinctl tests/test_kinctl.c tests/alloc_counter.c)
  target_link_libraries(test_kinctl ismpc_kinctl PkgConfig::CHECK m)
  # the library is C++: link with the C++ driver (libstdc++)
  set_target_properties(test_kinctl PROPERTIES LINKER_LANGUAGE CXX)
  target_compile_definitions(test_kinctl PRIVATE
    _POSIX_C_SOURCE=200809L ISMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    KINCTL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data/kinctl")
  add_test(NAME kinctl COMMAND test_kinctl)
  set_tests_properties(kinctl PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600" TIMEOUT 900)
endif()
