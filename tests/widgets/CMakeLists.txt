# tests/widgets: one QtTest per widget of widgets/ that has behaviour, linking tof_widgets only
# (no app/). Every test function is a CTest entry of its own, widgets_<Class>_<function>, run
# under Xvfb as a process of its own (tof_add_qtest_functions, cmake/TofTestEntries.cmake: the
# functions come from the source's private slots, so a new function needs no CMake line).
set(CMAKE_AUTOMOC ON)

add_library(tof_widget_test_support STATIC widget_test_support.cpp)
target_link_libraries(tof_widget_test_support PUBLIC tof_widgets Qt6::Test PRIVATE tof_warnings)

# tof_widget_test(<file stem> <Class>): tests/widgets/<stem>_test.cpp.
# All of them, for a build that runs them: cmake --build --preset ci --target tof_widget_tests
add_custom_target(tof_widget_tests)

function(tof_widget_test stem class)
  set(target tof_widget_${stem}_test)
  add_executable(${target} ${stem}_test.cpp)
  add_dependencies(tof_widget_tests ${target})
  target_link_libraries(${target} PRIVATE tof_widget_test_support tof_warnings opencv_imgcodecs)
  # (300 s: the classifier comparisons took over 60 s under stress-ng --cpu 2 beside the suite)
  tof_add_qtest_functions(${target} widgets_${class} ${stem}_test.cpp LAUNCHER ${TOF_XVFB} LABELS gui widgets TIMEOUT 300)
endfunction()

tof_widget_test(frame_browser FrameBrowser)
tof_widget_test(timeline_strip TimelineStrip)
tof_widget_test(frame_image_view FrameImageView)
tof_widget_test(tag_layout TagLayout)
tof_widget_test(label_panel LabelPanel)
tof_widget_test(preprocess_panel PreprocessPanel)
tof_widget_test(flow_bar FlowBar)
tof_widget_test(wheel_guard WheelGuard)
tof_widget_test(import_dialog ImportDialog)
tof_widget_test(evaluation_panel EvaluationPanel)
tof_widget_test(point_cloud_view PointCloudView)
tof_widget_test(latest_job LatestJob)

tof_widget_test(chart_reset ChartReset)
target_link_libraries(tof_widget_chart_reset_test PRIVATE Qt6::Charts)

tof_widget_test(model_info_view ModelInfoView)
target_link_libraries(tof_widget_model_info_view_test PRIVATE Qt6::Charts)
target_compile_definitions(tof_widget_model_info_view_test PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")

tof_widget_test(classifier_comparison ClassifierComparison)
target_link_libraries(tof_widget_classifier_comparison_test PRIVATE Qt6::Charts)
target_compile_definitions(tof_widget_classifier_comparison_test PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}"
  TOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # ../shared/data for the UW sample
