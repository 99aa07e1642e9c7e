# tests/widgets: one QtTest per widget of widgets/ that has behaviour, linking tof_widgets only
# (no app/). Every test function is a CTest entry of its own, widgets_<Class>_<function>, run
# under Xvfb: after each build the executable lists its functions (-functions), and CTest reads
# that list when it runs (as gtest_discover_tests does), so a new function needs no CMake line.
set(CMAKE_AUTOMOC ON)

# Quoted, so the screen argument stays one argument in the generated test file.
set(tof_widget_xvfb "")
foreach(arg IN LISTS TOF_XVFB)
  string(APPEND tof_widget_xvfb " [==[${arg}]==]")
endforeach()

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
  set(functions ${CMAKE_CURRENT_BINARY_DIR}/${target}_functions.txt)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DOUT=${functions}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/list_functions.cmake
    BYPRODUCTS ${functions} VERBATIM)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${target}_tests.cmake CONTENT "\
if(EXISTS [==[${functions}]==])
  file(STRINGS [==[${functions}]==] functions)
  foreach(fn IN LISTS functions)
    string(REGEX REPLACE \"\\\\(\\\\)$\" \"\" fn \"\${fn}\")
    add_test(widgets_${class}_\${fn}${tof_widget_xvfb} [==[$<TARGET_FILE:${target}>]==] \${fn})
    set_tests_properties(widgets_${class}_\${fn} PROPERTIES LABELS \"gui;widgets\" TIMEOUT 60)
  endforeach()
else()
  add_test(widgets_${class}_NOT_BUILT [==[${CMAKE_COMMAND}]==] -E echo \"build ${target} first\")
  set_tests_properties(widgets_${class}_NOT_BUILT PROPERTIES WILL_FAIL TRUE)
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/${target}_tests.cmake)
endfunction()

tof_widget_test(frame_browser FrameBrowser)
tof_widget_test(timeline_strip TimelineStrip)
tof_widget_test(frame_image_view FrameImageView)
tof_widget_test(label_panel LabelPanel)
tof_widget_test(preprocess_panel PreprocessPanel)
tof_widget_test(flow_bar FlowBar)
tof_widget_test(wheel_guard WheelGuard)
tof_widget_test(import_dialog ImportDialog)
tof_widget_test(evaluation_panel EvaluationPanel)
tof_widget_test(point_cloud_view PointCloudView)

tof_widget_test(model_info_view ModelInfoView)
target_link_libraries(tof_widget_model_info_view_test PRIVATE Qt6::Charts)
target_compile_definitions(tof_widget_model_info_view_test PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}")

tof_widget_test(classifier_comparison ClassifierComparison)
target_link_libraries(tof_widget_classifier_comparison_test PRIVATE Qt6::Charts)
target_compile_definitions(tof_widget_classifier_comparison_test PRIVATE TOF_SCREENSHOT_DIR="${TOF_SCREENSHOT_DIR}"
  TOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # ../shared/data for the UW sample
