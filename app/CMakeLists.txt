add_subdirectory(tofcli)
add_subdirectory(workbench)
add_subdirectory(tofworkbench)
