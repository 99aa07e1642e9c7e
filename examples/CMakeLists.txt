# Example consumers of the installed runtime. A project of its own, built against an install:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/usr/local   (or wherever it went)
#   cmake --build build-examples
# tests/runtime/install_example_test.sh does exactly this against a temporary prefix.
cmake_minimum_required(VERSION 3.16)
project(tof_runtime_examples LANGUAGES C CXX)

find_package(ToFWorkbench 0.1 REQUIRED)

# C++: a frame from .npy arrays, optionally compared with tofcli predict's output.
add_executable(tof_predict_frame predict_frame.cpp)
target_compile_features(tof_predict_frame PRIVATE cxx_std_17)
target_link_libraries(tof_predict_frame PRIVATE ToF::runtime)

# C: the same library through tof/runtime.h.
add_executable(tof_predict_plane predict_plane.c)
target_link_libraries(tof_predict_plane PRIVATE ToF::runtime)
