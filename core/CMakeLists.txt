# tof_core: all computation and file formats. No Qt, no rendering (see architecture.md).
add_library(tof_core STATIC
  error/errors.h
  task/progress.cpp
  task/thread_priority.cpp
  memory/allocator.cpp
  memory/huge_pages.cpp
  memory/memory_bound.cpp
  serial/atomic_file.cpp
  serial/staging_folder.cpp
  serial/folder_copy.cpp
  serial/json_file.cpp
  serial/utf8.cpp
  serial/digest.cpp
  serial/natural_order.cpp
  camera/camera_model.cpp
  camera/rig.cpp
  io/image_io.cpp
  io/codecs/codecs.cpp
  io/codecs/png.cpp
  io/codecs/tiff.cpp
  io/codecs/jpeg.cpp
  io/codecs/bmp.cpp
  io/codecs/pnm.cpp
  io/frame.cpp
  io/recording.cpp
  io/frame_cache.cpp
  io/npy.cpp
  io/exr_depth.cpp
  io/indexed_png.cpp
  labels/class_table.cpp
  labels/class_table_json.cpp
  labels/label_edit.cpp
  labels/label_journal.cpp
  labels/seed_classes.cpp
  project/project.cpp
  project/label_recovery.cpp
  project/label_export.cpp
  project/project_setup.cpp
  project/project_lock.cpp
  project/class_edits.cpp
  project/label_store.cpp
  edit/edit_history.cpp
  importers/import_plan.cpp
  importers/format_registry.cpp
  importers/depth_coding.cpp
  importers/frame_pairing.cpp
  importers/image_frames.cpp
  importers/known_calibrations.cpp
  importers/label_classes.cpp
  importers/formats/azure_kinect.cpp
  importers/formats/azure_mkv.cpp
  importers/formats/cleargrasp.cpp
  importers/formats/image_folder.cpp
  importers/formats/nyu.cpp
  importers/formats/pcd.cpp
  importers/formats/sun.cpp
  importers/formats/tum.cpp
  importers/formats/washington.cpp
  exporters/cloud_export.cpp
  importers/detail/azure_mkv.cpp
  importers/detail/file_layout.cpp
  importers/detail/intrinsics_files.cpp
  importers/detail/pcd_frames.cpp
  importers/detail/mat_v5.cpp
  importers/uw_scene_boxes.cpp
  imaging/colour_map.cpp
  imaging/lab.cpp
  imaging/overlay.cpp
  geometry/point_cloud.cpp
  geometry/surface.cpp
  geometry/fpfh.cpp
  geometry/pcl_reference.cpp
  geometry/detail/pcl_peers_loader.cpp
  objects/segmentation.cpp
  objects/plane_fit.cpp
  objects/table_region.cpp
  objects/components.cpp
  objects/object_builder.cpp
  objects/pcl_segmentation.cpp
  objects/detection_match.cpp
  preprocess/preprocess.cpp
  features/feature_spec.cpp
  features/frame_features.cpp
  features/recording_features.cpp
  features/feature_cache.cpp
  registration/registration.cpp
  calib/checkerboard.cpp
  calib/calibration.cpp
  calib/detail/opencv_camera.cpp
  calib/rig_adjustment.cpp
  calib/calibration_report.cpp
  calib/depth_check.cpp
  calib/image_sets.cpp
  distributed/collective_batch.cpp
  distributed/communicator.cpp
  forest/forest.cpp
  forest/forest_predict.cpp
  forest/pixel_forest.cpp
  forest/sharded_training.cpp
  forest/model_file.cpp
  forest/model_card.cpp
  forest/model_history.cpp
  forest/label_next.cpp
  forest/training_budget.cpp
  forest/live_trainer.cpp
  forest/batch_predict.cpp
  forest/sweep.cpp
  forest/model_info.cpp
  session/project_session.cpp
  evaluation/metrics.cpp
  objects/descriptors.cpp
  objects/descriptor_json.cpp
  objects/descriptors_seed001.cpp
  objects/codebook.cpp
  objects/mpeg7.cpp
  objects/shape_measures.cpp
  objects/object_database.cpp
  objects/object_classifier.cpp
  objects/object_model_file.cpp
  objects/frame_recognition.cpp
  objects/motion_attention.cpp
  objects/collected_views.cpp
  objects/object_crossval.cpp
  objects/descriptor_table.cpp
  objects/object_crops.cpp
  objects/feature_reliability.cpp
  objects/labelled_views.cpp
  objects/instance_views.cpp
  objects/train_test.cpp
  objects/camshift.cpp
  objects/tracking.cpp
  experiments/seed_experiment.cpp
  experiments/real_experiment.cpp
  experiments/detail/experiment_common.cpp
  synth/scene.cpp
  synth/objects.cpp
  synth/synthetic_rig.cpp
  synth/renderer.cpp
  synth/generator.cpp
  synth/demo_project.cpp
  synth/instance_truth.cpp
)
target_include_directories(tof_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_core
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE tof_warnings opencv_imgproc opencv_calib3d opencv_features2d nlohmann_json::nlohmann_json TBB::tbb Threads::Threads PNG::PNG
  TIFF::TIFF JPEG::JPEG PkgConfig::XXHASH OpenEXR::OpenEXR ZLIB::ZLIB ${CMAKE_DL_LIBS})
# Start-up: what a program links is loaded before main, so core links no library that only a
# few commands need. Images go through libpng, libtiff and libjpeg-turbo (io/codecs), not
# OpenCV's imgcodecs (GDAL, GDCM and 139 libraries); FFmpeg is opened with dlopen when an .mkv
# is read (importers/detail/azure_mkv.cpp: its headers only); PCL's features, search and
# kd-tree run as the reference in the module below, loaded on the first call.
target_include_directories(tof_core SYSTEM PRIVATE $<TARGET_PROPERTY:PkgConfig::AVFORMAT,INTERFACE_INCLUDE_DIRECTORIES>)
include(GNUInstallDirs)
target_compile_definitions(tof_core PRIVATE TOF_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/modules"
  TOF_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/tofworkbench")
# The module's folder relative to the prefix, for the loader's program-relative look-up (under
# -DCMAKE_INSTALL_PREFIX=/usr Debian's LIBDIR is lib/x86_64-linux-gnu, not lib).
set_source_files_properties(geometry/detail/pcl_peers_loader.cpp PROPERTIES
  COMPILE_DEFINITIONS TOF_MODULE_RELATIVE_DIR="${CMAKE_INSTALL_LIBDIR}/tofworkbench")
set_target_properties(tof_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Sanitizer builds: the synthetic scene's ray caster and renderer make the recordings most core
# tests start from, and instrumented they are what those tests spend their time in (castRay 36 to
# 47 times slower under ASan + UBSan at -O1 than in ci; a bad-input test on a synthetic recording,
# 0.4 s in ci, takes 17 s, two thirds of it here). -DTOF_SANITIZE_SYNTH_RENDERER=OFF builds these
# two files without the sanitizers so that the whole suite fits in an afternoon; the renderer's
# own tests (Synth*, TabletopObjects) are then run from a build with it ON (docs/reliability.md).
option(TOF_SANITIZE_SYNTH_RENDERER "Instrument core/synth/scene.cpp and renderer.cpp in sanitizer builds" ON)
if(NOT TOF_SANITIZE_SYNTH_RENDERER AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set_source_files_properties(synth/scene.cpp synth/renderer.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()

# MPI behind core/distributed/communicator.h (issue 25): tof_mpi, only when FindMPI finds it;
# tof_core never links MPI. What links tof_mpi gets TOF_HAVE_MPI.
if(TOF_WITH_MPI)
  add_library(tof_mpi STATIC distributed/mpi_communicator.cpp)
  target_link_libraries(tof_mpi PUBLIC tof_core MPI::MPI_C PRIVATE tof_warnings)
  target_compile_definitions(tof_mpi INTERFACE TOF_HAVE_MPI=1)
endif()

# The fuzz build has no PCL: the readers never load the module.
if(TOF_BUILD_FUZZERS)
  return()
endif()

# PCL itself, as the reference for FPFH and normals (tests, tofcli bench): a module that
# core/geometry/detail/pcl_peers_loader.cpp loads with dlopen. PCL's headers stay in it.
add_library(tof_pcl_peers MODULE geometry/detail/pcl_peers_module.cpp)
target_include_directories(tof_pcl_peers PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(tof_pcl_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tof_pcl_peers PRIVATE ${PCL_DEFINITIONS})
# Debian's PCL is built as C++14, where PCL's classes get Eigen's aligned operator new and delete
# (malloc and free); in C++17 Eigen leaves them out (aligned new does it), so this module made
# clouds with the global operator new that PCL's instantiations of their deleters then freed with
# free (ASan: alloc-dealloc-mismatch at ~shared_ptr<PointCloud>, Fpfh.OrganizedSearch...). The
# class operators PCL was built with, here too:
target_compile_definitions(tof_pcl_peers PRIVATE EIGEN_HAS_CXX17_OVERALIGN=0)
target_link_libraries(tof_pcl_peers PRIVATE tof_warnings opencv_core
  ${PCL_COMMON_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_FEATURES_LIBRARIES}
  ${PCL_SEGMENTATION_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES})
set_target_properties(tof_pcl_peers PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/modules)
add_dependencies(tof_core tof_pcl_peers)
install(TARGETS tof_pcl_peers LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tofworkbench)
