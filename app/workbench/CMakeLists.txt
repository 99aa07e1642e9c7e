# The workbench's window and startup, as a library so GUI tests drive the real thing.
set(CMAKE_AUTOMOC ON)
add_library(tof_workbench_app STATIC
  main_window.h
  main_window.cpp
  main_window_api.cpp
  main_window_reactions.h
  menu_builders.h
  menu_builders.cpp
  workbench_state.h
  workbench_state.cpp
  streams.h
  streams.cpp
  workspaces.h
  workspaces.cpp
  software_version.h
  software_version.cpp
  controllers/frame_display.h
  controllers/frame_display.cpp
  controllers/labelling_controller.h
  controllers/labelling_controller.cpp
  controllers/project_controller.h
  controllers/project_controller.cpp
  controllers/training_controller.h
  controllers/training_controller.cpp
  controllers/objects_controller.h
  controllers/objects_controller.cpp
  controllers/object_learning.h
  controllers/object_learning.cpp
  controllers/sweep_controller.h
  controllers/sweep_controller.cpp
  controllers/evaluation_tabs.h
  controllers/evaluation_tabs.cpp
  reactions/reaction.h
  reactions/reaction.cpp
  reactions/export_reactions.h
  reactions/export_reactions.cpp
  reactions/file_reactions.h
  reactions/file_reactions.cpp
  reactions/help_reactions.h
  reactions/help_reactions.cpp
  reactions/objects_reactions.h
  reactions/objects_reactions.cpp
  reactions/objects_export_reactions.h
  reactions/objects_export_reactions.cpp
  startup.h
  startup.cpp
)
target_link_libraries(tof_workbench_app PUBLIC tof_widgets Qt6::Svg PRIVATE tof_warnings tof_build_info)
# Help > About names the libraries' versions (VTK's and oneTBB's as loaded); Help > User Guide
# falls back to the source tree's docs/guide when not installed.
target_link_libraries(tof_workbench_app PRIVATE VTK::CommonCore TBB::tbb)
set_source_files_properties(reactions/help_reactions.cpp PROPERTIES
  COMPILE_DEFINITIONS "TOF_PCL_VERSION=\"${PCL_VERSION}\";TOF_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
qt_add_resources(tof_workbench_app "tof_workbench_resources"
  PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources FILES ${PROJECT_SOURCE_DIR}/resources/icons/tofworkbench.svg)

# Every user-visible string goes through tr(); lupdate scans app and widgets sources
# (cmake --build . --target update_translations), lrelease embeds the .qm under :/i18n.
file(GLOB_RECURSE TOF_TR_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/app/workbench/*.cpp ${PROJECT_SOURCE_DIR}/widgets/*.cpp)
qt_add_translations(tof_workbench_app
  TS_FILES ${PROJECT_SOURCE_DIR}/translations/tofworkbench_de.ts
  SOURCES ${TOF_TR_SOURCES}
  RESOURCE_PREFIX "/i18n"
  LUPDATE_OPTIONS -no-obsolete -locations none)
