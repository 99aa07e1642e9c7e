# The fuzz targets, one per reader (fuzz/fuzz_<name>.cpp, docs/reliability.md): read by
# fuzz/CMakeLists.txt (the libFuzzer programs of the fuzz preset, and tof_fuzz_replay of the
# normal build) and by tests/CMakeLists.txt (the entries fuzz_replay_<name>).
set(TOF_FUZZ_TARGETS
  recording_manifest frame_streams pcd label_png class_table class_file rig project
  pixel_model object_model collected_views tum_list azure_calibration azure_mkv
  intrinsics_file mat_v5 imported_frame)
