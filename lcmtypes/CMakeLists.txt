# LCM message types: generated at build time by Debian's lcm-gen (never the venv's), never
# committed. Outputs under ${ISMPC_LCMGEN} (<build>/lcmgen, set by the top CMakeLists.txt):
#   c/       C sources and headers, built into the static library ismpc_lcmtypes
#   python/  the `ismpc` Python package (tools put this directory on sys.path)
#   ismpc_lcmtypes.jar  Java classes, so that lcm-spy decodes our channels
set(LCM_GEN /usr/bin/lcm-gen)
if(NOT EXISTS ${LCM_GEN})
  message(FATAL_ERROR "lcm-gen not found at ${LCM_GEN}: run `make deps` (Debian package liblcm-bin)")
endif()
set(ISMPC_LCM_TYPES gait_command_t robot_state_t plan_t status_t sim_command_t)

set(lcm_files)
set(lcm_c_sources)
set(lcm_c_headers)
set(lcm_java_sources)
foreach(t ${ISMPC_LCM_TYPES})
  list(APPEND lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/ismpc_${t}.lcm)
  list(APPEND lcm_c_sources ${ISMPC_LCMGEN}/c/ismpc_${t}.c)
  list(APPEND lcm_c_headers ${ISMPC_LCMGEN}/c/ismpc_${t}.h)
  list(APPEND lcm_java_sources ${ISMPC_LCMGEN}/java/ismpc/${t}.java)
endforeach()

add_custom_command(
  OUTPUT ${lcm_c_sources} ${lcm_c_headers}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${ISMPC_LCMGEN}/c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ISMPC_LCMGEN}/c
  COMMAND ${LCM_GEN} -c --c-cpath ${ISMPC_LCMGEN}/c --c-hpath ${ISMPC_LCMGEN}/c ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: C types"
  VERBATIM)

# lcm-gen -p appends to __init__.py: always regenerate into a clean directory.
add_custom_command(
  OUTPUT ${ISMPC_LCMGEN}/python/ismpc/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${ISMPC_LCMGEN}/python
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ISMPC_LCMGEN}/python
  COMMAND ${LCM_GEN} -p --ppath ${ISMPC_LCMGEN}/python ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: Python types"
  VERBATIM)

find_program(JAVAC javac)
find_program(JAR jar)
set(ISMPC_LCM_JAR ${ISMPC_LCMGEN}/ismpc_lcmtypes.jar)
if(JAVAC AND JAR AND EXISTS /usr/share/java/lcm.jar)
  add_custom_command(
    OUTPUT ${ISMPC_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${ISMPC_LCMGEN}/java
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ISMPC_LCMGEN}/java/classes
    COMMAND ${LCM_GEN} -j --jpath ${ISMPC_LCMGEN}/java ${lcm_files}
    COMMAND ${JAVAC} -nowarn -encoding UTF-8 -cp /usr/share/java/lcm.jar -d ${ISMPC_LCMGEN}/java/classes
            ${lcm_java_sources}
    COMMAND ${JAR} cf ${ISMPC_LCM_JAR} -C ${ISMPC_LCMGEN}/java/classes .
    DEPENDS ${lcm_files}
    COMMENT "lcm-gen: Java types -> ismpc_lcmtypes.jar"
    VERBATIM)
  add_custom_target(ismpc_lcmtypes_java ALL DEPENDS ${ISMPC_LCM_JAR})
else()
  message(WARNING "javac/jar or /usr/share/java/lcm.jar missing: no jar for lcm-spy (make deps installs them)")
endif()
add_custom_target(ismpc_lcmtypes_python ALL DEPENDS ${ISMPC_LCMGEN}/python/ismpc/__init__.py)

# Generated C does not compile with -pedantic -Werror (function-pointer/void* comparisons): plain
# warnings only, sanitizers kept so that ASan sees the whole daemon.
add_library(ismpc_lcmtypes STATIC ${lcm_c_sources})
set(lcm_opts -w)
if(ISMPC_SANITIZE)
  list(APPEND lcm_opts -fsanitize=address,undefined -fno-omit-frame-pointer)
endif()
set_property(TARGET ismpc_lcmtypes PROPERTY COMPILE_OPTIONS ${lcm_opts})
set_property(TARGET ismpc_lcmtypes PROPERTY C_STANDARD 99)
target_include_directories(ismpc_lcmtypes PUBLIC ${ISMPC_LCMGEN}/c)
target_link_libraries(ismpc_lcmtypes PUBLIC PkgConfig::LCM)
