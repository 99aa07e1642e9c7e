add_subdirectory(tofcli)
add_subdirectory(workbench)
