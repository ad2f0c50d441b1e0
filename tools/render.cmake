# ismpc-render: off-screen pictures of the robot from an LCM log (snapshots, stroboscopic
# composites) through OSMesa + GLU + libpng. Optional: without any of the three, or without the
# robot model library (ismpc_robotctl), nothing is built and the rest of the project is unaffected.
#
#   ismpc_render   static library: render.h's OSMesa backend, the scene, the PNG writer, the walk
#                  drawn (recording.h: an LCM log, a running simulation, ismpc-plan's CSVs)
#   ismpc-render   the command-line tool
#
# Link order matters: OSMesa before GLU, and never libGL/libOpenGL (glvnd's dispatch would take
# the gl* calls and every picture would be blank). glu.pc's Requires.private (opengl) is left out
# of a shared link, so PkgConfig::ISMPC_GLU brings -lGLU alone. ISMPC_HAVE_RENDER tells
# tests/render.cmake whether the tool exists.
set(ISMPC_HAVE_RENDER OFF)
pkg_check_modules(ISMPC_OSMESA QUIET IMPORTED_TARGET osmesa)
pkg_check_modules(ISMPC_GLU QUIET IMPORTED_TARGET glu)
pkg_check_modules(ISMPC_LIBPNG QUIET IMPORTED_TARGET libpng)
set(render_missing)
foreach(m OSMESA GLU LIBPNG)
  if(NOT ISMPC_${m}_FOUND)
    string(TOLOWER ${m} name)
    list(APPEND render_missing ${name})
  endif()
endforeach()

if(render_missing)
  message(STATUS "ismpc-render not built: pkg-config finds no ${render_missing} "
                 "(Debian: libosmesa6-dev libglu1-mesa-dev libpng-dev)")
elseif(NOT TARGET ismpc_robotctl)
  message(STATUS "ismpc-render not built: no robot model library (target ismpc_robotctl)")
else()
  set(ISMPC_HAVE_RENDER ON)
  add_library(ismpc_render STATIC
    tools/render/render_osmesa.c
    tools/render/scene.c
    tools/render/scene_draw.c
    tools/render/png_write.c
    tools/render/recording.c
    tools/render/recording_csv.c
    tools/render/recording_live.c)
  # "render/render.h" from the tool and the tests
  target_include_directories(ismpc_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_compile_definitions(ismpc_render PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(ismpc_render PUBLIC ismpc_robotctl ismpc_lcmtypes ismpc_toolsupport
                        PkgConfig::ISMPC_OSMESA PkgConfig::ISMPC_GLU PkgConfig::ISMPC_LIBPNG m)

  add_executable(ismpc-render tools/ismpc_render.c tools/render/render_options.c)
  target_compile_definitions(ismpc-render PRIVATE _POSIX_C_SOURCE=200809L
                             ISMPC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(ismpc-render ismpc_render ismpc_toolsupport ismpc_lcmtypes)
  # the model library is C++ inside
  set_target_properties(ismpc-render PROPERTIES LINKER_LANGUAGE CXX)
endif()
