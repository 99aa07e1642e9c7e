# tofworkbench: the GUI executable, a thin main over tof_workbench_app.
add_executable(tofworkbench main.cpp)
target_link_libraries(tofworkbench PRIVATE tof_workbench_app tof_warnings tof_build_info)
