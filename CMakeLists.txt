cmake_minimum_required(VERSION 3.25)
project(ptnsb VERSION 0.1.0 LANGUAGES CXX)

# ptnsb: prescribed-time formation tracking with null-space-based collision avoidance on Box2D.
# Dependencies point one way: model <- controller <- scene, checks; plant (Box2D) <- sim <- app;
# render depends on model/sim snapshots only, never on Box2D.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are static and also linked into a Python extension module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Default the build type only when we are the project being built: a parent that includes ptnsb
# with add_subdirectory keeps its own CMAKE_BUILD_TYPE, set or not.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)

# Off by default, so a consumer's newer compiler never fails on a new warning; the project's own
# presets (CMakePresets.json) turn it on.
option(PTNSB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(PTNSB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PTNSB_SANITIZE_THREAD "Build with ThreadSanitizer (the tsan preset)" OFF)
# Program, tests, benchmarks and install rules default to on only when ptnsb is the top-level
# project: under add_subdirectory a parent gets the libraries (ptnsb::ptnsb, ptnsb::render) alone,
# and CLI11, GoogleTest and RapidCheck are not needed.
option(PTNSB_BUILD_APP "Build the ptnsb program (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(PTNSB_BUILD_TESTS "Build the tests (needs PTNSB_BUILD_APP)" ${PROJECT_IS_TOP_LEVEL})
option(PTNSB_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
# The tests labelled `long` (ctest --preset long); the sanitizer presets skip them, as CI runs none
# of them there.
option(PTNSB_BUILD_LONG_TESTS "Build the tests labelled long (needs PTNSB_BUILD_TESTS)" ON)
option(PTNSB_INSTALL "Generate the install rules (libraries, headers, CMake package, ptnsb.pc)"
  ${PROJECT_IS_TOP_LEVEL})
option(PTNSB_BUILD_RENDER "Build the OSMesa renderer" ON)
option(PTNSB_BUILD_FUZZ "Build the libFuzzer targets (clang only; the fuzz preset)" OFF)
# The Python module `ptnsb` (python/, docs/python.md): needs pybind11 and NumPy, and configuring
# fails when they are missing. The sanitize, tsan and fuzz presets switch it off: an extension
# module built with a sanitizer cannot be loaded by a plain python3 (the sanitizer's runtime must
# be the first library of the process). Like the program, on by default only at the top level.
option(PTNSB_BUILD_PYTHON "Build the Python module (pybind11, NumPy)" ${PROJECT_IS_TOP_LEVEL})

# ccache (Debian's, from .ci/setup), on in the project's release preset: a rebuild on the same
# machine, and the package tests' builds of the same sources from another directory (a clone for
# pip, add_subdirectory), become cache hits. CCACHE_BASEDIR makes paths below it relative, so a
# tree laid out alike elsewhere under it hashes alike; -Werror changes no object, only whether the
# build fails, so it is left out of the hash (the presets turn it on, a consumer's build does not).
option(PTNSB_CCACHE "Compile through ccache (needs ccache on PATH)" OFF)
set(PTNSB_CCACHE_BASEDIR "${PROJECT_SOURCE_DIR}" CACHE PATH
  "ccache's base_dir: paths below it are hashed relative to the compiler's working directory")
if(PTNSB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(PTNSB_CCACHE_PROGRAM ccache)
  if(NOT PTNSB_CCACHE_PROGRAM)
    message(FATAL_ERROR "PTNSB_CCACHE is ON but ccache was not found: install it (Debian: "
      "apt-get install ccache, as .ci/setup does) or configure with -DPTNSB_CCACHE=OFF")
  endif()
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PTNSB_CCACHE_BASEDIR}
    CCACHE_IGNOREOPTIONS=-Werror ${PTNSB_CCACHE_PROGRAM})
endif()

# Unity builds (CMake's): each target's sources compiled in batches of 8 per translation unit, so
# the headers they share (the STL, Eigen, GoogleTest, pybind11) are parsed once per batch: the
# full build's compile time falls by about a third (docs/benchmarks.md, "Build"). Names at file
# scope (anonymous namespaces, statics) must therefore be unique within a target. Off for a
# quicker edit-compile cycle on one file: -DPTNSB_UNITY_BUILD=OFF.
option(PTNSB_UNITY_BUILD "Compile each target's sources in unity batches" ON)
if(PTNSB_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_library(ptnsb_warnings INTERFACE)
target_compile_options(ptnsb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${PTNSB_WARNINGS_AS_ERRORS}>:-Werror>)
# float-cast-overflow is not part of -fsanitize=undefined: a double beyond FLT_MAX handed to Box2D
# (radius, velocity, dt) would be undefined behaviour nobody sees.
# PTNSB_SANITIZER_FLAGS: the same flags, for the install test's consumer project (a program
# built without them cannot link the instrumented static libraries).
set(PTNSB_SANITIZER_FLAGS "")
if(PTNSB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  set(PTNSB_SANITIZER_FLAGS
    "-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all")
endif()
if(PTNSB_SANITIZE_THREAD)
  if(PTNSB_SANITIZE)
    message(FATAL_ERROR "PTNSB_SANITIZE_THREAD and PTNSB_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  set(PTNSB_SANITIZER_FLAGS "-fsanitize=thread -fno-omit-frame-pointer")
endif()
if(PTNSB_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PTNSB_BUILD_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
  endif()
  # Our code is instrumented for coverage; yaml-cpp, muparser and Box2D are the uninstrumented
  # system libraries, so coverage guidance comes from the loader, the check and the controller.
  # FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (libFuzzer's convention) lowers the loader's memory
  # bounds (include/ptnsb/scene/procedural.hpp) so that no input needs gigabytes to load.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(box2d REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Random123 is header-only and has no CMake package: the counter-based generator of
# src/base/counter_random.cpp (only there, so an installed ptnsb does not need it).
find_path(PTNSB_RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT PTNSB_RANDOM123_INCLUDE_DIR)
  message(FATAL_ERROR "Random123/philox.h not found: install Debian's librandom123-dev "
                      "(bash .ci/setup does), or set PTNSB_RANDOM123_INCLUDE_DIR")
endif()
if(PTNSB_BUILD_TESTS AND NOT PTNSB_BUILD_APP)
  message(FATAL_ERROR "PTNSB_BUILD_TESTS needs PTNSB_BUILD_APP (the tests run the ptnsb program)")
endif()
if(PTNSB_BUILD_APP)
  find_package(CLI11 REQUIRED)
endif()

add_subdirectory(src)
if(PTNSB_BUILD_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(PTNSB_BUILD_APP)
  add_subdirectory(src/app)
endif()
if(PTNSB_INSTALL)
  include(cmake/install.cmake)  # libraries, public headers, ptnsbConfig.cmake, ptnsb.pc, bin/ptnsb
endif()
if(PTNSB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PTNSB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PTNSB_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(PTNSB_BUILD_BENCH)
  add_subdirectory(tests/bench)  # benchmark programs (not tests): docs/benchmarks.md
endif()
