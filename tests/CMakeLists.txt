# Tests: GoogleTest for core, QtTest under Xvfb for the GUI, shell tests for the command lines.
include(GoogleTest)
find_program(TOF_XVFB_RUN xvfb-run REQUIRED)
set(TOF_XVFB ${TOF_XVFB_RUN} -a -s "-screen 0 1600x1000x24")
set(TOF_SCREENSHOT_DIR ${CMAKE_BINARY_DIR}/screenshots)
# Every GUI test function and every tofcli check is a CTest entry of its own (cmake/TofTestEntries.cmake).
include(TofTestEntries)

add_library(tof_test_support STATIC support/test_support.cpp)
target_include_directories(tof_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(tof_test_support PRIVATE TOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tof_test_support PUBLIC GTest::gtest PRIVATE tof_warnings)

add_executable(tof_core_tests
  core/camera/camera_model_test.cpp
  core/camera/rig_io_test.cpp
  core/io/recording_test.cpp
  core/edit/edit_history_test.cpp
  core/io/frame_cache_test.cpp
  core/io/bad_input_test.cpp
  core/io/npy_test.cpp
  core/serial/atomic_file_test.cpp
  core/serial/digest_test.cpp
  core/serial/staging_folder_test.cpp
  core/serial/json_file_test.cpp
  core/serial/natural_order_test.cpp
  core/serial/utf8_test.cpp
  core/io/indexed_png_test.cpp
  core/io/image_codecs_test.cpp
  core/importers/pcd_reader_test.cpp
  core/memory/huge_pages_test.cpp
  core/importers/import_test.cpp
  core/importers/azure_mkv_test.cpp
  core/importers/import_conventions_test.cpp
  core/importers/format_registry_test.cpp
  core/exporters/cloud_export_test.cpp
  core/project/project_test.cpp
  core/project/project_setup_test.cpp
  core/project/project_lock_test.cpp
  core/project/manifest_bad_input_test.cpp
  core/project/class_edits_test.cpp
  core/project/label_store_test.cpp
  core/labels/label_edit_test.cpp
  core/labels/label_journal_test.cpp
  core/imaging/colour_map_test.cpp
  core/imaging/overlay_test.cpp
  core/synth/synth_test.cpp
  core/synth/checkerboard_test.cpp
  core/synth/tof_size_test.cpp
  core/synth/tabletop_objects_test.cpp
  core/calib/rig_calibration_test.cpp
  core/calib/opencv_sample_test.cpp
  core/calib/calibration_bad_input_test.cpp
  core/calib/depth_check_test.cpp
  core/calib/checkerboard_detection_test.cpp
  core/calib/image_sets_test.cpp
  core/registration/registration_test.cpp
  core/registration/azure_kinect_registration_test.cpp
  core/forest/forest_test.cpp
  core/forest/label_next_test.cpp
  core/forest/training_budget_test.cpp
  core/forest/live_trainer_test.cpp
  core/forest/model_history_test.cpp
  core/forest/sweep_test.cpp
  core/session/project_session_test.cpp
  core/geometry/surface_test.cpp
  core/geometry/fpfh_test.cpp
  core/preprocess/preprocess_test.cpp
  core/features/frame_features_test.cpp
  core/features/object_mix_frames.cpp
  core/forest/pixel_forest_test.cpp
  core/forest/pixel_predict_test.cpp
  core/forest/model_info_test.cpp
  core/distributed/collective_batch_test.cpp
  core/evaluation/metrics_test.cpp
  core/experiments/seed_experiment_test.cpp
  core/experiments/real_experiment_test.cpp
  core/objects/segmentation_test.cpp
  core/objects/segmentation_real_test.cpp
  core/objects/descriptors_test.cpp
  core/objects/descriptors_pipeline_test.cpp
  core/objects/descriptor_fixtures.cpp
  core/objects/classifier_test.cpp
  core/objects/frame_recognition_test.cpp
  core/objects/learning_test.cpp
  core/objects/lighting_test.cpp
  core/objects/crossval_folds_test.cpp
  core/objects/crossval_confusion_test.cpp
  core/objects/tracking_test.cpp
  core/fuzz/fuzz_regression_test.cpp
)
target_link_libraries(tof_core_tests PRIVATE tof_core tof_test_support tof_warnings GTest::gtest_main
  opencv_calib3d opencv_imgproc opencv_imgcodecs opencv_ml TBB::tbb)
# cv::CamShift, the peer of core/objects/camshift.h (core does not link the video module).
target_link_libraries(tof_core_tests PRIVATE opencv_video)
# The importer tests write OpenEXR depth and zlib-compressed .mat files as other tools do.
target_link_libraries(tof_core_tests PRIVATE OpenEXR::OpenEXR ZLIB::ZLIB)
# The codec tests write PNG, TIFF and JPEG variants with the libraries themselves, and compare
# core's PCD reader with PCL's (peers: imgcodecs above, pcl_io here; core links neither).
target_link_libraries(tof_core_tests PRIVATE PNG::PNG TIFF::TIFF JPEG::JPEG ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
target_include_directories(tof_core_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
gtest_discover_tests(tof_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# Kill tests (issue 21 item 2): a writer painting through the label journal, saving rigs,
# exporting models or importing, SIGKILLed at seeded moments; what it leaves must open whole.
add_executable(tof_kill_writer kill/kill_writer.cpp)
target_include_directories(tof_kill_writer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_kill_writer PRIVATE tof_core tof_warnings)
add_executable(tof_kill_tests kill/kill_test.cpp)
target_link_libraries(tof_kill_tests PRIVATE tof_core tof_test_support tof_warnings GTest::gtest_main)
target_compile_definitions(tof_kill_tests PRIVATE TOF_KILL_WRITER="$<TARGET_FILE:tof_kill_writer>")
add_dependencies(tof_kill_tests tof_kill_writer)
gtest_discover_tests(tof_kill_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS kill TIMEOUT 180)

# Resource bounds (issue 21 item 5): memory while scrubbing a long recording, headers asking for
# more memory than the machine has, a full disk during import, export, label and model saves.
# Each test in its own process (gtest_discover_tests), so the peak resident set is the test's own.
# ScrubMemory decodes 20,000 frames: about 6 minutes on this machine under load, hence the timeout.
add_executable(tof_resource_tests
  core/resource/scrub_memory_test.cpp
  core/resource/disk_full_test.cpp
  core/resource/memory_bound_test.cpp
)
target_link_libraries(tof_resource_tests PRIVATE tof_core tof_test_support tof_warnings GTest::gtest_main)
gtest_discover_tests(tof_resource_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core TIMEOUT 1800)

# The fuzz targets in the normal build (fuzz/replay_main.cpp): the fixture makes the seed corpus
# as scripts/fuzz.sh does (synthetic files from tofcli, hand-written index files, and the real
# files of ../shared/data when it is there), then each target replays its seeds and up to 2,000
# rounds of seeded mutations of them (at most 10 s; 0.05 to 10 s on this machine): a crash, or an
# exception other than tof::Error escaping a reader, fails the entry.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
set(tof_fuzz_corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_replay/corpus)
add_test(NAME fuzz_replay_corpus COMMAND ${CMAKE_COMMAND} -E env TOFCLI=$<TARGET_FILE:tofcli>
  FUZZ_REPLAY=$<TARGET_FILE:tof_fuzz_replay> FUZZ_CORPUS_DIR=${tof_fuzz_corpus}
  ${PROJECT_SOURCE_DIR}/scripts/fuzz-corpus.sh)
set_tests_properties(fuzz_replay_corpus PROPERTIES FIXTURES_SETUP fuzz_replay_corpus LABELS core TIMEOUT 300)
foreach(t IN LISTS TOF_FUZZ_TARGETS)
  add_test(NAME fuzz_replay_${t} COMMAND tof_fuzz_replay ${t} -mutations=2000 -max_total_time=10 ${tof_fuzz_corpus}/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES FIXTURES_REQUIRED fuzz_replay_corpus LABELS core TIMEOUT 300)
endforeach()

# Reads past the end of a heap buffer caught in the normal build (guard pages after operator new's
# large blocks; tests/core/guard). It replaces operator new, which ASan and TSan replace too.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_executable(tof_guard_page_tests core/guard/guard_page_test.cpp)
  target_link_libraries(tof_guard_page_tests PRIVATE tof_core tof_test_support tof_warnings GTest::gtest_main)
  gtest_discover_tests(tof_guard_page_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endif()

set(CMAKE_AUTOMOC ON)
add_executable(tof_workbench_gui_tests app/workbench_gui_test.cpp)
target_compile_definitions(tof_workbench_gui_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
# tof_widget_test_support (tests/widgets): events sent straight to a widget, as the widget tests send them.
target_link_libraries(tof_workbench_gui_tests PRIVATE tof_workbench_app tof_widget_test_support Qt6::Test Qt6::Charts tof_warnings
  opencv_imgproc opencv_imgcodecs)
# Each function copies the demo project the fixture makes once per run (made afresh, by tofcli).
set(tof_gui_demo ${CMAKE_CURRENT_BINARY_DIR}/workbench_gui_demo.current)  # (a link: app/make_test_demo.sh)
add_test(NAME workbench_gui_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/make_test_demo.sh $<TARGET_FILE:tofcli>
  ${CMAKE_CURRENT_BINARY_DIR}/workbench_gui_demo)
set_tests_properties(workbench_gui_demo PROPERTIES FIXTURES_SETUP workbench_gui_demo LABELS gui TIMEOUT 300)
# Its cleaner removes old demo sets but none a test is copying (lock files; a stand-in for tofcli).
add_test(NAME workbench_gui_demo_cleaner COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/make_test_demo_test.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/app/make_test_demo.sh)
set_tests_properties(workbench_gui_demo_cleaner PROPERTIES LABELS gui TIMEOUT 60)
tof_add_qtest_functions(tof_workbench_gui_tests workbench_gui app/workbench_gui_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES FIXTURES_REQUIRED workbench_gui_demo ENVIRONMENT TOF_TEST_DEMO=${tof_gui_demo})

# The synthetic recordings (and object k-NN models) the GUI tests open, rendered once per run
# (tests/app/test_recordings.h): the fixture test_recordings, which the functions below copy.
add_executable(tof_test_recordings app/make_test_recordings.cpp)
target_include_directories(tof_test_recordings PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_test_recordings PRIVATE tof_core tof_warnings TBB::tbb)
add_test(NAME test_recordings COMMAND tof_test_recordings ${CMAKE_CURRENT_BINARY_DIR}/test_recordings)
set_tests_properties(test_recordings PROPERTIES FIXTURES_SETUP test_recordings LABELS gui TIMEOUT 300)
set(tof_uses_test_recordings FIXTURES_REQUIRED test_recordings
  ENVIRONMENT TOF_TEST_RECORDINGS=${CMAKE_CURRENT_BINARY_DIR}/test_recordings.current)
# The workbench_gui functions that open them too (beside the demo project): the big frames
# (640x480 ToF, 1280x960 colour), a moved recording, a class merge over removed recordings.
foreach(fn bigFramesRegisterTheirColourInTheBackground projectWithAMovedRecordingOpensAndLocatesIt
    classMergeReachesTheLabelsOfRemovedAndMovedRecordings)
  set_property(TEST workbench_gui_${fn} APPEND PROPERTY FIXTURES_REQUIRED test_recordings)
  set_property(TEST workbench_gui_${fn} APPEND PROPERTY ENVIRONMENT TOF_TEST_RECORDINGS=${CMAKE_CURRENT_BINARY_DIR}/test_recordings.current)
endforeach()

# The Objects workspace (app/workbench/controllers/objects_controller, widgets/objects).
add_executable(tof_objects_workspace_tests app/objects_workspace_test.cpp)
target_compile_definitions(tof_objects_workspace_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
target_link_libraries(tof_objects_workspace_tests PRIVATE tof_workbench_app tof_test_support Qt6::Test tof_warnings)
tof_add_qtest_functions(tof_objects_workspace_tests objects_workspace app/objects_workspace_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES ${tof_uses_test_recordings})
# The Objects workspace's exports (app/workbench/reactions/objects_export_reactions).
add_executable(tof_objects_export_tests app/objects_export_test.cpp)
target_link_libraries(tof_objects_export_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings opencv_imgcodecs)
target_compile_definitions(tof_objects_export_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
tof_add_qtest_functions(tof_objects_export_tests objects_export app/objects_export_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES ${tof_uses_test_recordings})
# Learn an object by showing it, recognise it on another recording, track it against the truth.
add_executable(tof_objects_learn_track_tests app/objects_learn_track_test.cpp)
target_link_libraries(tof_objects_learn_track_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings opencv_imgproc)
target_compile_definitions(tof_objects_learn_track_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
tof_add_qtest_functions(tof_objects_learn_track_tests objects_learn_track app/objects_learn_track_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES ${tof_uses_test_recordings})
# The Objects workspace's settings kept from one session to the next.
add_executable(tof_objects_settings_tests app/objects_settings_test.cpp)
target_link_libraries(tof_objects_settings_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
tof_add_qtest_functions(tof_objects_settings_tests objects_settings app/objects_settings_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES ${tof_uses_test_recordings})

# Workspaces (app/workbench/workspaces): Ctrl+1..5, remembered arrangements, the views' share.
add_executable(tof_workspaces_tests app/workspaces_test.cpp)
target_compile_definitions(tof_workspaces_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
target_link_libraries(tof_workspaces_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
tof_add_qtest_functions(tof_workspaces_tests workspaces app/workspaces_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300
  PROPERTIES ${tof_uses_test_recordings})
# The label journal in the workbench (issue 21 item 2): a stroke recovered after a kill, a journal
# that cannot be made.
add_executable(tof_label_journal_gui_tests app/label_journal_gui_test.cpp)
target_compile_definitions(tof_label_journal_gui_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
target_link_libraries(tof_label_journal_gui_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
tof_add_qtest_functions(tof_label_journal_gui_tests label_journal_gui app/label_journal_gui_test.cpp
  LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300 PROPERTIES ${tof_uses_test_recordings})

# Switching recordings while the one before is still reading a frame (issue 22 item 3): no wait.
add_executable(tof_recording_switch_gui_tests app/recording_switch_test.cpp)
target_link_libraries(tof_recording_switch_gui_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
add_dependencies(tof_recording_switch_gui_tests tof_test_recordings)
tof_add_qtest_functions(tof_recording_switch_gui_tests recording_switch_gui app/recording_switch_test.cpp
  LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300 PROPERTIES ${tof_uses_test_recordings})

# Opening a project while a class edit is being written (issue 22 item 3): the open waits for the
# writing lane, not the GUI thread.
add_executable(tof_open_during_class_edit_gui_tests app/open_during_class_edit_test.cpp)
target_link_libraries(tof_open_during_class_edit_gui_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
add_dependencies(tof_open_during_class_edit_gui_tests tof_test_recordings)
tof_add_qtest_functions(tof_open_during_class_edit_gui_tests open_during_class_edit_gui app/open_during_class_edit_test.cpp
  LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 300 PROPERTIES ${tof_uses_test_recordings})

# A project the workbench cannot own (issue 21's bad input): a read-only folder, a project another
# program holds; one CTest entry per test function.
add_executable(tof_project_folder_gui_tests app/project_folder_gui_test.cpp)
target_link_libraries(tof_project_folder_gui_tests PRIVATE tof_workbench_app Qt6::Test tof_warnings)
foreach(fn readOnlyProjectOpensWithPaintingOffAndSaveAsMakesACopyToPaintIn projectAnotherProgramHoldsIsRefusedNamingItAndTheShownOneStays
    projectOnAPathWithSpacesAndNonAsciiCharactersPaintsTrainsAndExports)
  add_test(NAME project_folder_gui_${fn} COMMAND ${TOF_XVFB} $<TARGET_FILE:tof_project_folder_gui_tests> ${fn})
  set_tests_properties(project_folder_gui_${fn} PROPERTIES LABELS gui TIMEOUT 300 ${tof_uses_test_recordings})
endforeach()
# Building a test that copies the fixture's recordings builds the fixture too.
foreach(t tof_workbench_gui_tests tof_objects_workspace_tests tof_objects_export_tests tof_objects_learn_track_tests tof_objects_settings_tests
    tof_workspaces_tests tof_label_journal_gui_tests tof_project_folder_gui_tests)
  add_dependencies(${t} tof_test_recordings)
endforeach()

# Tuning forests visually: parameter sweeps (widgets/forest/sweep_panel, controllers/sweep_controller)
# and the decision path under the cursor.
add_executable(tof_tuning_gui_tests app/tuning_test.cpp)
target_compile_definitions(tof_tuning_gui_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")
target_link_libraries(tof_tuning_gui_tests PRIVATE tof_workbench_app Qt6::Test Qt6::Charts tof_warnings)
tof_add_qtest_functions(tof_tuning_gui_tests tuning_gui app/tuning_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 600
  PROPERTIES FIXTURES_REQUIRED workbench_gui_demo ENVIRONMENT TOF_TEST_DEMO=${tof_gui_demo})

# Help > About's text and the user guide's location (app/workbench/reactions/help_reactions).
add_executable(tof_help_reactions_tests app/help_reactions_test.cpp)
target_link_libraries(tof_help_reactions_tests PRIVATE tof_workbench_app tof_build_info Qt6::Test tof_warnings)
target_compile_definitions(tof_help_reactions_tests PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}"
  TOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # ../shared/data for the import plan in German
tof_add_qtest_functions(tof_help_reactions_tests help_reactions app/help_reactions_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui TIMEOUT 60)

# The user guide's screenshots (docs/guide/images): made by scripts/guide-screenshots.sh, not a test
# and not built by default, so CI pays nothing for them.
add_executable(tof_guide_screenshots EXCLUDE_FROM_ALL app/guide_screenshots.cpp)
target_compile_definitions(tof_guide_screenshots PRIVATE TOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tof_guide_screenshots PRIVATE tof_workbench_app Qt6::Test Qt6::Charts tof_warnings opencv_imgproc)

# The tofcli scripts: tofcli_<script>_run runs one, tofcli_<script>_<check> is each check's outcome.
tof_add_script_checks(tofcli_commands app/tofcli_test.sh tofcli LABELS cli TIMEOUT 600)
tof_add_script_checks(tofcli_objects app/tofcli_objects_test.sh tofcli LABELS cli TIMEOUT 300)
tof_add_script_checks(tofcli_models app/tofcli_models_test.sh tofcli LABELS cli TIMEOUT 300)
tof_add_script_checks(tofcli_sweep app/tofcli_sweep_test.sh tofcli LABELS cli TIMEOUT 300)
tof_add_script_checks(tofcli_model_info app/tofcli_model_info_test.sh tofcli LABELS cli TIMEOUT 300)
# --mpi under mpirun (issue 25): skipped (77) without mpirun or a tofcli built without MPI.
foreach(part train apply real)
  add_test(NAME tofcli_mpi_${part} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/tofcli_mpi_test.sh $<TARGET_FILE:tofcli> ${part})
  # Under ASan (the asan preset) leaks are not checked here: Open MPI's MPI_Init and MPI_Finalize
  # leave hundreds of blocks allocated by its components, which MPI_Finalize unloads, so their
  # stacks name no module a suppression could match (docs/reliability.md). The rest of ASan and
  # UBSan still applies; the same training and prediction code is leak-checked in the core tests.
  set_tests_properties(tofcli_mpi_${part} PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 180
    ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
endforeach()

add_test(NAME tofworkbench_command_line
  COMMAND ${TOF_XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/app/tofworkbench_test.sh $<TARGET_FILE:tofworkbench> ${TOF_SCREENSHOT_DIR})
set_tests_properties(tofworkbench_command_line PROPERTIES LABELS gui TIMEOUT 300)

# Bad input around a whole project (issue 21): two workbenches on one project, paths with spaces
# and non-ASCII characters, newer versions, a read-only folder; tofcli and tofworkbench as
# separate processes, one CTest entry per part.
foreach(part lock path newer readonly cli)
  add_test(NAME project_bad_input_${part} COMMAND ${TOF_XVFB} ${CMAKE_CURRENT_SOURCE_DIR}/app/project_bad_input_test.sh
    $<TARGET_FILE:tofcli> $<TARGET_FILE:tofworkbench> ${part})
  set_tests_properties(project_bad_input_${part} PROPERTIES LABELS gui SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

add_test(NAME startup_libraries COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/startup_libraries_test.sh
  $<TARGET_FILE:tofcli> $<TARGET_FILE:tofworkbench>)
set_tests_properties(startup_libraries PROPERTIES LABELS cli)

add_test(NAME no_binary_links_qt5 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_qt5.sh
  $<TARGET_FILE:tofcli> $<TARGET_FILE:tofworkbench> $<TARGET_FILE:tof_workbench_gui_tests> $<TARGET_FILE:tof_core_tests>)

# The widgets of widgets/ one by one (tests/widgets: a QtTest each, a CTest entry per function).
add_subdirectory(widgets)

# Includes that point up a layer (core -> Qt, widgets or app; widgets -> app) or across core's
# declared module graph (a new dependency, a cycle) fail here; the table is in the script.
add_test(NAME include_layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})

# A core file that opens a namespace other than its module's tof::<module> (plain tof only for the
# vocabulary modules error, camera and task; others only to forward-declare) fails here.
add_test(NAME core_namespaces COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_namespaces.py ${PROJECT_SOURCE_DIR})

# Unfinished entries, and lupdate into a temporary copy (what the update_translations target runs:
# qt_add_translations in app/workbench writes the project file) must change nothing.
add_test(NAME german_translation_complete
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/translations_complete_test.sh ${PROJECT_SOURCE_DIR}/translations/tofworkbench_de.ts
    $<TARGET_FILE:Qt6::lupdate> ${CMAKE_BINARY_DIR}/app/workbench/.lupdate/tof_workbench_app_project.cmake
    ${Qt6LinguistTools_DIR}/GenerateLUpdateProject.cmake)

# Benchmarks: built with the tests, run by hand (they print figures; nothing is asserted on time).
add_executable(tof_workbench_latency bench/workbench_latency.cpp)
target_link_libraries(tof_workbench_latency PRIVATE tof_workbench_app Qt6::Test tof_warnings opencv_core)

# Descriptor extraction time per object (core/objects; docs/experiments/objects.md, "Descriptors").
add_executable(tof_descriptor_bench bench/descriptor_bench.cpp core/objects/descriptor_fixtures.cpp)
target_link_libraries(tof_descriptor_bench PRIVATE tof_core tof_test_support tof_warnings opencv_core opencv_imgproc opencv_imgcodecs)
# The label journal's appends while the writing lane checkpoints (issue 21 item 2; not a test).
add_executable(tof_label_journal_bench bench/label_journal_bench.cpp)
target_include_directories(tof_label_journal_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_label_journal_bench PRIVATE tof_core tof_warnings)
# The whole frame from depth and colour to posteriors, stage by stage, with digests of the results
# (issue 19 item 2; docs/forest.md).
add_executable(tof_whole_frame_bench bench/whole_frame_bench.cpp)
target_include_directories(tof_whole_frame_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_whole_frame_bench PRIVATE tof_core tof_warnings TBB::tbb)
