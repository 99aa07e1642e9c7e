# Warnings and build speed settings shared by every target of the project.
find_program(TOF_CCACHE ccache)
if(TOF_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER "${TOF_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${TOF_CCACHE}")
endif()

# Release builds at -O2: -O3 costs build minutes on 2 cores and gains little here.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

add_library(tof_warnings INTERFACE)
target_compile_options(tof_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wno-unused-parameter)
if(TOF_WARNINGS_AS_ERRORS)
  target_compile_options(tof_warnings INTERFACE -Werror)
endif()
