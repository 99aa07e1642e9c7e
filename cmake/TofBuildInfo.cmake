# tof_build_info: a header with the version, the project's licence (LICENSE) and build commit (cmake/tof_build_info.cmake),
# refreshed by every build and rewritten only when the commit changes.
#   target_link_libraries(x PRIVATE tof_build_info)  then  #include "tof_build_info.h"
include(TofProjectInfo)
set(TOF_BUILD_INFO_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(tof_build_info_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${TOF_BUILD_INFO_DIR}/tof_build_info.h
    -DVERSION=${PROJECT_VERSION} -DLICENSE=${TOF_LICENSE} -P ${PROJECT_SOURCE_DIR}/cmake/tof_build_info.cmake
  BYPRODUCTS ${TOF_BUILD_INFO_DIR}/tof_build_info.h
  COMMENT "" VERBATIM)
add_library(tof_build_info INTERFACE)
target_include_directories(tof_build_info INTERFACE ${TOF_BUILD_INFO_DIR})
add_dependencies(tof_build_info tof_build_info_header)
