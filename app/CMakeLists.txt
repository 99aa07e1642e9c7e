add_subdirectory(tofcli)
add_subdirectory(workbench)
add_subdirectory(tofworkbench)

# Install rules: cmake/TofInstall.cmake.
