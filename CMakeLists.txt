cmake_minimum_required(VERSION 3.25)
# C is needed: VTK's exported targets mention MPI::MPI_C (see ../shared/docs/platform.md).
project(ToFWorkbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOF_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(TOF_BUILD_TESTS "Build the test suite" ON)
# The fuzz preset: tof_core and the libFuzzer targets in fuzz/ only (clang, no Qt, VTK or PCL).
option(TOF_BUILD_FUZZERS "Build only tof_core and the libFuzzer targets (fuzz/, docs/reliability.md)" OFF)
if(TOF_BUILD_FUZZERS)
  set(TOF_BUILD_TESTS OFF)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(TofCompilerOptions)
include(TofDependencies)

add_subdirectory(core)
if(TOF_BUILD_FUZZERS)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(runtime)
add_subdirectory(python)

# Install rules, man pages, icons (cmake/TofInstall.cmake) and the .deb (cmake/TofPackaging.cmake).
include(TofInstall)
include(TofPackaging)

if(TOF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(fuzz)  # tof_fuzz_replay: the fuzz targets without libFuzzer
  add_subdirectory(tests)
  add_subdirectory(tests/package)
  add_subdirectory(tests/runtime)
endif()
