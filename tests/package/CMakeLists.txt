# Tests of what is installed and packaged (cmake/TofInstall.cmake, cmake/TofPackaging.cmake).
find_program(TOF_APPSTREAMCLI appstreamcli)
if(TOF_APPSTREAMCLI)
  add_test(NAME install_metainfo_valid
    COMMAND ${TOF_APPSTREAMCLI} validate --no-net --pedantic ${PROJECT_SOURCE_DIR}/resources/tofworkbench.metainfo.xml)
else()
  add_test(NAME install_metainfo_valid COMMAND ${CMAKE_COMMAND} -E echo "SKIP: appstreamcli not found (Debian: appstream)")
  set_tests_properties(install_metainfo_valid PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()

add_test(NAME package_deb_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_install_test.sh ${CMAKE_BINARY_DIR}/CPackConfig.cmake)
set_tests_properties(package_deb_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
