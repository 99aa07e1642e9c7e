# The Python module tofworkbench (python/tofworkbench_module.cpp over the runtime library), built
# when pybind11 is found (Debian: pybind11-dev; scripts/install-deps.sh installs it), for Debian's
# own /usr/bin/python3 and installed beside the rest. docs/runtime.md.
option(TOF_BUILD_PYTHON "Build the Python module tofworkbench when pybind11 is found" ON)
if(NOT TOF_BUILD_PYTHON)
  return()
endif()
set(TOF_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python the module is built for and tested with (Debian's)")
set(Python_EXECUTABLE ${TOF_PYTHON})
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(STATUS "pybind11 or Python headers not found: the Python module tofworkbench is not built")
  return()
endif()
message(STATUS "Python module tofworkbench: pybind11 ${pybind11_VERSION}, Python ${Python_VERSION} (${Python_EXECUTABLE})")

# NO_EXTRAS: no link-time optimisation (minutes on 2 cores for a thin wrapper).
pybind11_add_module(tofworkbench_python MODULE NO_EXTRAS tofworkbench_module.cpp)
set_target_properties(tofworkbench_python PROPERTIES OUTPUT_NAME tofworkbench
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(tofworkbench_python PRIVATE tof_runtime tof_warnings)

# Debian's python3 reads /usr/lib/python3/dist-packages (the .deb's place); for another prefix
# set PYTHONPATH to PREFIX/lib/python3/dist-packages, or choose the folder here.
include(GNUInstallDirs)
set(TOF_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Where the module is installed (relative to the prefix)")
file(RELATIVE_PATH _tof_py_to_lib /${TOF_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(tofworkbench_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_tof_py_to_lib}")
install(TARGETS tofworkbench_python LIBRARY DESTINATION ${TOF_PYTHON_INSTALL_DIR} COMPONENT python)
