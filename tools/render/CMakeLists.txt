# ismpc-render: off-screen pictures of the robot from an LCM log (snapshots, stroboscopic
# composites) through OSMesa + GLU + libpng. Optional: without any of the three, or without the
# robot model library (ismpc_robotctl), nothing is built and the rest of the project is unaffected.
#
#   ismpc_render   static library: render.h's OSMesa backend, the scene, the PNG writer, the walk
#                  drawn (recording.h: an LCM log, a running simulation, ismpc-plan's CSVs)
#   ismpc-render   the command-line tool (tools/CMakeLists.txt, when ismpc_render is built)
#
# Link order matters: OSMesa before GLU, and never libGL/libOpenGL (glvnd's dispatch would take
# the gl* calls and every picture would be blank). glu.pc's Requires.private (opengl) is left out
# of a shared link, so PkgConfig::ISMPC_GLU brings -lGLU alone. The tests ask for the target
# (tests/render/CMakeLists.txt: if(TARGET ismpc_render)); GLOBAL: the tool and the tests, in
# other folders, link these too.
pkg_check_modules(ISMPC_OSMESA QUIET IMPORTED_TARGET GLOBAL osmesa)
pkg_check_modules(ISMPC_GLU QUIET IMPORTED_TARGET GLOBAL glu)
pkg_check_modules(ISMPC_LIBPNG QUIET IMPORTED_TARGET GLOBAL libpng)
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
  add_library(ismpc_render STATIC
    render_osmesa.c
    scene.c
    scene_draw.c
    png_write.c
    recording.c
    recording_csv.c
    recording_live.c)
  # "render/render.h" from the tool and the tests
  target_include_directories(ismpc_render PUBLIC ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(ismpc_render PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(ismpc_render PUBLIC ismpc_robotctl ismpc_lcmtypes ismpc_toolsupport
                        PkgConfig::ISMPC_OSMESA PkgConfig::ISMPC_GLU PkgConfig::ISMPC_LIBPNG m)
endif()
