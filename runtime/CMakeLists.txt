# tof_runtime: a shared library that applies a .tofforest model to one frame of plain arrays
# (docs/runtime.md). Public headers name only standard types: include/tof/runtime.hpp (C++,
# pimpl) and include/tof/runtime.h (C ABI).
#
# It is made from core's own compiled objects, not a second build of core's sources: the static
# archive libtof_core.a is linked as a file, so the linker takes only the members the runtime's
# calls reach (model file, features, preprocessing, surface, FPFH, forest; no image codecs,
# importers, calibration or objects), and --exclude-libs keeps their symbols out of the dynamic
# table. The libraries linked are named here, not inherited from tof_core's link line: a member
# that starts needing anything else fails this link (--no-undefined) rather than silently
# pulling it in. tests/runtime/runtime_links_test.sh checks what the .so needs.
include(GNUInstallDirs)
add_library(tof_runtime SHARED src/model.cpp src/calibration.cpp src/c_api.cpp
  include/tof/runtime.hpp include/tof/runtime.h src/engine.h)
add_library(ToF::runtime ALIAS tof_runtime)
target_include_directories(tof_runtime
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tof_runtime PRIVATE tof_warnings $<TARGET_FILE:tof_core>
  opencv_imgproc opencv_core TBB::tbb PkgConfig::XXHASH Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
add_dependencies(tof_runtime tof_core)
set_property(TARGET tof_runtime APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:tof_core>)
target_link_options(tof_runtime PRIVATE LINKER:--exclude-libs,ALL LINKER:--no-undefined LINKER:--as-needed)
target_compile_definitions(tof_runtime PRIVATE TOF_RUNTIME_VERSION="${PROJECT_VERSION}")
set_target_properties(tof_runtime PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION 0 EXPORT_NAME runtime)
