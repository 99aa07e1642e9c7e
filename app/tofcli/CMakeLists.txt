# tofcli: the headless commands. Links only tof_core.
add_executable(tofcli
  main.cpp
  cli_common.cpp
  synth_command.cpp
  recording_commands.cpp
  import_command.cpp
  export_command.cpp
  labels_command.cpp
  project_command.cpp
  models_command.cpp
  model_info_command.cpp
  demo_command.cpp
  calibrate_command.cpp
  depth_check_command.cpp
  forest_bench_command.cpp
  forest_commands.cpp
  distributed_commands.cpp
  sweep_command.cpp
  sweep_plot.cpp
  bench_command.cpp
  recording_bench.cpp
  label_next_bench.cpp
  experiment_command.cpp
  objects_command.cpp
  objects_bench.cpp
  objects_model_commands.cpp
  objects_track_command.cpp
  objects_train_test.cpp
  segmentation_options.cpp
  version.cpp
)
target_link_libraries(tofcli PRIVATE tof_core tof_warnings CLI11::CLI11 TBB::tbb opencv_ml nlohmann_json::nlohmann_json
  tof_build_info)
# --mpi on train, predict and evaluate (distributed_commands.cpp) when MPI is found.
if(TOF_WITH_MPI)
  target_link_libraries(tofcli PRIVATE tof_mpi)
endif()
# --version: the build commit (cmake/TofBuildInfo.cmake) and PCL's version (the module links it).
include(TofBuildInfo)
add_dependencies(tofcli tof_build_info_header)
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS
  "TOF_PCL_VERSION=\"${PCL_VERSION}\";TOF_QT_VERSION=\"${Qt6_VERSION}\";TOF_VTK_VERSION=\"${VTK_VERSION}\"")
