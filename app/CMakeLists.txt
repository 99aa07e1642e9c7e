add_subdirectory(tofcli)
add_subdirectory(workbench)
add_subdirectory(tofworkbench)

include(GNUInstallDirs)
install(TARGETS tofworkbench tofcli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/resources/tofworkbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/tofworkbench.svg
  DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
