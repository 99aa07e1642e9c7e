# The runtime library and the Python module (docs/runtime.md): one fixture makes the data
# (make_runtime_data.sh: the demo recording's frames, two models, tofcli predict's output), then
# the C++/C test, the pytest suite, the link check and the installed-package example use it.
set(TOF_RUNTIME_TEST_DATA ${CMAKE_CURRENT_BINARY_DIR}/data)

# Reads frames and label PNGs with core's readers, to hand them over as .npy (test-only).
add_executable(tof_runtime_data_tool runtime_data_tool.cpp)
target_link_libraries(tof_runtime_data_tool PRIVATE tof_core tof_warnings opencv_core)

add_executable(tof_runtime_tests runtime_test.cpp)
target_include_directories(tof_runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_link_libraries(tof_runtime_tests PRIVATE tof_runtime tof_warnings GTest::gtest_main Threads::Threads)

add_test(NAME runtime_data COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_runtime_data.sh
  $<TARGET_FILE:tofcli> $<TARGET_FILE:tof_runtime_data_tool> ${TOF_RUNTIME_TEST_DATA})
set_tests_properties(runtime_data PROPERTIES FIXTURES_SETUP tof_runtime_data LABELS runtime TIMEOUT 120)

add_test(NAME runtime_cpp COMMAND tof_runtime_tests)
set_tests_properties(runtime_cpp PROPERTIES FIXTURES_REQUIRED tof_runtime_data LABELS runtime
  ENVIRONMENT TOF_RUNTIME_DATA=${TOF_RUNTIME_TEST_DATA})

set(_tof_runtime_linked $<TARGET_FILE:tof_runtime>)
set(_tof_with_python 0)
if(TARGET tofworkbench_python)
  set(_tof_with_python 1)
  list(APPEND _tof_runtime_linked $<TARGET_FILE:tofworkbench_python>)
  # Debian's python3 and pytest (python3-pytest), not another python on PATH.
  add_test(NAME runtime_python COMMAND ${TOF_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(runtime_python PROPERTIES FIXTURES_REQUIRED tof_runtime_data LABELS runtime
    ENVIRONMENT "TOF_RUNTIME_DATA=${TOF_RUNTIME_TEST_DATA};TOF_RUNTIME_LIBRARY=$<TARGET_FILE:tof_runtime>;PYTHONPATH=$<TARGET_FILE_DIR:tofworkbench_python>;PYTHONDONTWRITEBYTECODE=1")
endif()
add_test(NAME runtime_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime_links_test.sh ${_tof_runtime_linked})
set_tests_properties(runtime_links PROPERTIES LABELS runtime)

add_test(NAME runtime_install_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_example_test.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${TOF_RUNTIME_TEST_DATA} ${_tof_with_python})
set_tests_properties(runtime_install_example PROPERTIES FIXTURES_REQUIRED tof_runtime_data LABELS runtime TIMEOUT 300)
