# Finds every third-party dependency, in the order ../shared/docs/platform.md found to work
# on Debian 12: Qt6 first, MPI before VTK, PCL with VTK switched off (its VTK pulls Qt5),
# then VTK with non-Qt modules only. Nothing here may bring in Qt5.

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
# Images are decoded by the libraries made for them (core/io/codecs); OpenCV's imgcodecs is for
# the tests' comparisons only (Debian's pulls in GDAL, GDCM and 139 libraries at start-up).
find_package(TIFF REQUIRED)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
# OpenEXR depth images (core/io/exr_depth.cpp only): channels by name, which imgcodecs hides.
find_package(OpenEXR 3 REQUIRED)
# features2d: cv::SIFT for seed 001's dense SIFT (core/objects; it needs flann, imgproc, core only).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d ml video)
# FFmpeg's demuxer for Azure Kinect .mkv recordings (core/importers/detail/azure_mkv.cpp only,
# its headers: the libraries are opened with dlopen when an .mkv is read).
find_package(PkgConfig REQUIRED)
pkg_check_modules(AVFORMAT REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash>=0.8)

# tofcli train/predict/evaluate --mpi (core/distributed, library tof_mpi): on when MPI is found.
if(NOT TOF_BUILD_FUZZERS)
  find_package(MPI COMPONENTS C)
endif()
option(TOF_WITH_MPI "Build tof_mpi: tofcli train, predict and evaluate --mpi over MPI (docs/scale-out.md)" ${MPI_C_FOUND})
if(TOF_WITH_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "TOF_WITH_MPI is on but CMake's FindMPI found no MPI (Debian: libopenmpi-dev openmpi-bin)")
endif()

# The fuzz build (TOF_BUILD_FUZZERS) needs only what tof_core links: no PCL, Qt or VTK.
if(TOF_BUILD_FUZZERS)
  return()
endif()

set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree features filters sample_consensus segmentation)
set(CMAKE_DISABLE_FIND_PACKAGE_VTK OFF)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent
  Charts Svg LinguistTools)

find_package(MPI REQUIRED COMPONENTS C)
set(TOF_VTK_MODULES CommonCore CommonDataModel CommonColor RenderingCore RenderingOpenGL2
  InteractionStyle RenderingFreeType RenderingAnnotation FiltersSources)
find_package(VTK 9.1 REQUIRED COMPONENTS ${TOF_VTK_MODULES})
set(TOF_VTK_TARGETS "")
foreach(m IN LISTS TOF_VTK_MODULES)
  list(APPEND TOF_VTK_TARGETS VTK::${m})
endforeach()

if(TOF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  find_package(benchmark QUIET)
endif()
