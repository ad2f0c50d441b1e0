cmake_minimum_required(VERSION 3.18)
project(ismpc VERSION 0.1.0 LANGUAGES C CXX)

# Build options -------------------------------------------------------------------------------
option(ISMPC_WERROR "Treat warnings as errors (CI)" OFF)
option(ISMPC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ISMPC_TESTS "Build the Check unit tests" ON)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# C++17 only inside simd's physics and the kinematic controller (ODE, urdfdom, Eigen); lib/ and
# ismpcd stay C99.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(ISMPC_WARNINGS -Wall -Wextra -pedantic -Wshadow
    $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes> $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>)
if(ISMPC_WERROR)
  list(APPEND ISMPC_WARNINGS -Werror)
endif()
add_compile_options(${ISMPC_WARNINGS})
if(ISMPC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every executable and static library at the build root, as before the per-folder layout: the
# tests, the scripts and the Makefile run <build>/ismpcd, <build>/simd, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
include(GNUInstallDirs)

# Imported targets that more than one folder links (or that static libraries pass on to
# consumers in other folders): found here, visible everywhere below.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_package(Threads REQUIRED)

# Shared by the folders: the generated LCM types (lcmtypes/CMakeLists.txt) and the shipped
# scenarios, the paper's simulations and the robots' walks (tools/README.md), which the tests,
# the demo and ismpc-bench run.
set(ISMPC_LCMGEN ${PROJECT_BINARY_DIR}/lcmgen)
set(ISMPC_SCENARIO_DIR ${PROJECT_SOURCE_DIR}/tools/scenarios)

# One folder, one CMakeLists.txt. Order matters only where a folder asks whether a target exists
# (if(TARGET ...)): tools/ asks for daemons/robotctl's library, tests/ for the daemons and tools.
add_subdirectory(lib)         # the library: plain C99, libm only
add_subdirectory(lcmtypes)    # LCM message types, generated at build time
add_subdirectory(daemons)     # daemons/common, ismpcd, robotctl, simd
add_subdirectory(tools)       # the command-line and LCM tools, ismpc-render

if(ISMPC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
