# libFuzzer targets, one per reader (docs/reliability.md). Only with -DTOF_BUILD_FUZZERS=ON,
# the fuzz preset: clang, tof_core built with -fsanitize=fuzzer-no-link,address,undefined, the
# targets linked with -fsanitize=fuzzer (libFuzzer's main). scripts/fuzz.sh builds and runs them.
set(TOF_FUZZ_TARGETS
  recording_manifest frame_streams pcd label_png class_table class_file rig project
  pixel_model object_model collected_views tum_list azure_calibration azure_mkv
  intrinsics_file mat_v5 imported_frame)
foreach(t IN LISTS TOF_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE tof_core nlohmann_json::nlohmann_json)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The list scripts/fuzz.sh runs.
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${TOF_FUZZ_TARGETS}")
