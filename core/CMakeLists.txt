# tof_core: all computation and file formats. No Qt, no rendering (see architecture.md).
add_library(tof_core STATIC
  error/errors.h
  task/progress.cpp
  task/thread_priority.cpp
  memory/allocator.cpp
  memory/huge_pages.cpp
  camera/camera_model.cpp
  camera/rig.cpp
  io/atomic_file.cpp
  io/detail/json_file.cpp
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
  io/digest.cpp
  io/indexed_png.cpp
  labels/class_table.cpp
  labels/class_table_json.cpp
  labels/label_edit.cpp
  project/project.cpp
  project/label_export.cpp
  project/project_setup.cpp
  importers/import_plan.cpp
  exporters/cloud_export.cpp
  importers/detail/azure_mkv.cpp
  importers/detail/file_layout.cpp
  importers/detail/intrinsics_files.cpp
  importers/detail/pcd_frames.cpp
  importers/detail/mat_v5.cpp
  imaging/colour_map.cpp
  geometry/point_cloud.cpp
  geometry/surface.cpp
  geometry/fpfh.cpp
  geometry/pcl_reference.cpp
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
  forest/forest.cpp
  forest/pixel_forest.cpp
  forest/model_file.cpp
  forest/model_card.cpp
  forest/label_next.cpp
  forest/batch_predict.cpp
  evaluation/metrics.cpp
  experiments/seed_experiment.cpp
  experiments/real_experiment.cpp
  experiments/detail/experiment_common.cpp
  synth/scene.cpp
  synth/objects.cpp
  synth/synthetic_rig.cpp
  synth/renderer.cpp
  synth/generator.cpp
  synth/demo_project.cpp
)
target_include_directories(tof_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_core
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE tof_warnings opencv_imgproc opencv_calib3d nlohmann_json::nlohmann_json TBB::tbb Threads::Threads PNG::PNG
  TIFF::TIFF JPEG::JPEG PkgConfig::XXHASH OpenEXR::OpenEXR ZLIB::ZLIB ${CMAKE_DL_LIBS}
  ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_FEATURES_LIBRARIES})
# PCL stays inside core's .cpp files (geometry/fpfh.cpp); its headers never reach a public one.
target_include_directories(tof_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tof_core PRIVATE ${PCL_DEFINITIONS})
# Start-up: what a program links is loaded before main, so core links no library that only a
# few commands need. Images go through libpng, libtiff and libjpeg-turbo (io/codecs), not
# OpenCV's imgcodecs (GDAL, GDCM and 139 libraries); FFmpeg is opened with dlopen when an .mkv
# is read (importers/detail/azure_mkv.cpp: its headers only).
target_include_directories(tof_core SYSTEM PRIVATE $<TARGET_PROPERTY:PkgConfig::AVFORMAT,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(tof_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
