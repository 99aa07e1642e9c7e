# tof_widgets: Qt6 widgets over tof_core, and the VTK 3D view (VTK stays in its .cpp).
set(CMAKE_AUTOMOC ON)
add_library(tof_widgets STATIC
  common/image_convert.cpp
  common/chart_reset.h
  common/chart_reset.cpp
  common/core_error_text.h
  common/core_error_text.cpp
  common/task_runner.h
  common/task_runner.cpp
  common/task_scheduler.h
  common/task_scheduler.cpp
  common/latest_job.h
  common/latest_job.cpp
  common/task_progress.h
  common/task_progress.cpp
  common/edit_command.h
  common/scrolling.h
  common/scrolling.cpp
  common/wheel_guard.h
  common/wheel_guard.cpp
  common/flow_bar.h
  common/flow_bar.cpp
  views/frame_image_view.h
  views/frame_image_view.cpp
  views/tag_layout.h
  views/tag_layout.cpp
  views/point_cloud_view.h
  views/point_cloud_view.cpp
  views/point_cloud_render_window.cpp
  browser/frame_browser.h
  browser/frame_browser.cpp
  browser/timeline_strip.h
  browser/timeline_strip.cpp
  importing/import_dialog.h
  importing/import_dialog.cpp
  project/new_project_dialog.h
  project/new_project_dialog.cpp
  calibration/calibration_panel.h
  calibration/calibration_panel.cpp
  preprocess/preprocess_panel.h
  preprocess/preprocess_panel.cpp
  labelling/label_panel.h
  labelling/label_panel.cpp
  labelling/posterior_bars.h
  labelling/posterior_bars.cpp
  evaluation/evaluation_panel.h
  evaluation/evaluation_panel.cpp
  forest/model_info_view.h
  forest/model_info_view.cpp
  forest/sweep_panel.h
  forest/sweep_panel.cpp
  forest/sweep_heat_map.h
  forest/sweep_heat_map.cpp
  objects/objects_panel.h
  objects/objects_panel.cpp
  objects/classifier_comparison.h
  objects/classifier_comparison.cpp
)
target_compile_definitions(tof_widgets PUBLIC QT_NO_KEYWORDS)
target_link_libraries(tof_widgets
  PUBLIC tof_core Qt6::Widgets Qt6::OpenGLWidgets Qt6::Concurrent
  PRIVATE tof_warnings Qt6::OpenGL Qt6::Charts TBB::tbb ${TOF_VTK_TARGETS})
vtk_module_autoinit(TARGETS tof_widgets MODULES ${TOF_VTK_TARGETS})

# ASan builds (the asan preset): every program with the GL views loads Mesa's driver, which keeps
# two 56-byte blocks from its own start-up and is unloaded when the display closes; LeakSanitizer
# then reports them with no module to suppress them by (in 82 GUI entries, docs/reliability.md).
# Linked in (DT_NEEDED), the driver stays loaded to the end and its blocks stay reachable. The
# driver's file name is not its SONAME (swrast_dri.so, libgallium_dri.so), and the loader looks for
# the SONAME: a link of that name in the build tree is what is linked (its folder in the RUNPATH).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  find_file(TOF_LSAN_MESA_DRIVER swrast_dri.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri NO_DEFAULT_PATH)
  if(TOF_LSAN_MESA_DRIVER)
    execute_process(COMMAND objdump -p "${TOF_LSAN_MESA_DRIVER}" OUTPUT_VARIABLE dynamic ERROR_QUIET)
    string(REGEX MATCH "SONAME +([^\n ]+)" soname "${dynamic}")
    set(soname "${CMAKE_MATCH_1}")
    if(NOT soname)
      get_filename_component(soname "${TOF_LSAN_MESA_DRIVER}" NAME)
    endif()
    set(pinned "${CMAKE_BINARY_DIR}/lsan-pinned/${soname}")
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/lsan-pinned")
    file(CREATE_LINK "${TOF_LSAN_MESA_DRIVER}" "${pinned}" SYMBOLIC)
    target_link_libraries(tof_widgets INTERFACE "-Wl,--push-state,--no-as-needed" "${pinned}" "-Wl,--pop-state")
  endif()
endif()
