# Tests of what is installed and packaged (cmake/TofInstall.cmake, cmake/TofPackaging.cmake).
find_program(TOF_APPSTREAMCLI appstreamcli)
if(TOF_APPSTREAMCLI)
  add_test(NAME install_metainfo_valid
    COMMAND ${TOF_APPSTREAMCLI} validate --no-net --pedantic ${PROJECT_SOURCE_DIR}/resources/tofworkbench.metainfo.xml)
else()
  add_test(NAME install_metainfo_valid COMMAND ${CMAKE_COMMAND} -E echo "SKIP: appstreamcli not found (Debian: appstream)")
  set_tests_properties(install_metainfo_valid PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()

# The .deb, made once by CPack (a fixture) for the tests that unpack and install it.
set(TOF_TEST_DEB_DIR ${CMAKE_CURRENT_BINARY_DIR}/deb)
add_test(NAME package_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_deb.sh ${CMAKE_BINARY_DIR}/CPackConfig.cmake ${TOF_TEST_DEB_DIR})
set_tests_properties(package_deb PROPERTIES FIXTURES_SETUP tof_deb SKIP_RETURN_CODE 77 TIMEOUT 300)

# Unpacked (dpkg -x) and run from there; the Python module imported from it, on the runtime
# tests' frame and model (tests/runtime, fixture tof_runtime_data).
add_test(NAME package_deb_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_install_test.sh ${TOF_TEST_DEB_DIR}
    ${CMAKE_BINARY_DIR}/tests/runtime/data $<TARGET_EXISTS:tofworkbench_python>)
set_tests_properties(package_deb_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  FIXTURES_REQUIRED "tof_deb;tof_runtime_data")

# Installed with dpkg into a fresh root over an older version of itself (needs root: dpkg's
# maintainer scripts run chrooted).
add_test(NAME package_deb_upgrade COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_upgrade_test.sh ${TOF_TEST_DEB_DIR})
set_tests_properties(package_deb_upgrade PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 FIXTURES_REQUIRED tof_deb)

find_program(TOF_DESKTOP_FILE_VALIDATE desktop-file-validate)
if(TOF_DESKTOP_FILE_VALIDATE)
  add_test(NAME install_desktop_file_valid
    COMMAND ${TOF_DESKTOP_FILE_VALIDATE} ${PROJECT_SOURCE_DIR}/resources/tofworkbench.desktop)
  # Hints are advice; warnings and errors fail.
  set_tests_properties(install_desktop_file_valid PROPERTIES FAIL_REGULAR_EXPRESSION "error:|warning:")
else()
  add_test(NAME install_desktop_file_valid
    COMMAND ${CMAKE_COMMAND} -E echo "SKIP: desktop-file-validate not found (Debian: desktop-file-utils)")
  set_tests_properties(install_desktop_file_valid PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()

add_test(NAME install_bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bash_completion_test.sh $<TARGET_FILE:tofcli>
    ${PROJECT_SOURCE_DIR}/resources/tofcli.bash-completion)
