# What `cmake --install` puts where (relative to the prefix; the .deb uses /usr):
#   bin/tofworkbench, bin/tofcli
#   lib/tofworkbench/libtof_pcl_peers.so         (core/CMakeLists.txt: the PCL module, dlopen'ed)
#   share/applications/tofworkbench.desktop
#   share/icons/hicolor/{scalable,16x16..512x512}/apps/tofworkbench.{svg,png}
#   share/metainfo/org.tofworkbench.tofworkbench.metainfo.xml
#   share/man/man1/tofworkbench.1.gz, tofcli.1.gz, tofcli-COMMAND.1.gz (generated from --help,
#     gzip-compressed as Debian policy 12.1 asks)
#   share/doc/tofworkbench/copyright (machine-readable Debian copyright, from LICENSE)
#   share/bash-completion/completions/tofcli
#   share/doc/tofworkbench/guide/ (docs/guide: the user guide, Help > User Guide opens it) and the
#     docs/*.md pages it links to, in share/doc/tofworkbench/
#   lib/libtof_runtime.so.0 (+ .so link), include/tof/runtime.hpp and runtime.h,
#   lib/cmake/ToFWorkbench/ (find_package(ToFWorkbench) -> ToF::runtime)   component "runtime"
#   lib/python3/dist-packages/tofworkbench.*.so        (python/CMakeLists.txt, if pybind11 is found)
# The PNG icons and man pages are made by the build from resources/ and the built programs,
# so nothing generated is committed and nothing goes stale.
include(GNUInstallDirs)

install(TARGETS tofworkbench tofcli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/resources/tofworkbench.desktop
  DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/tofworkbench.metainfo.xml
  RENAME org.tofworkbench.tofworkbench.metainfo.xml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${PROJECT_SOURCE_DIR}/resources/tofcli.bash-completion RENAME tofcli
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# The user guide as it is in the sources (Markdown and its PNGs); the workbench looks for it at
# bin/../share/doc/tofworkbench/guide (app/workbench/reactions/help_reactions.cpp).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/guide/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tofworkbench/guide
  FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
# The pages the guide links to (../runtime.md, ...), so its links work where it is installed.
install(FILES ${PROJECT_SOURCE_DIR}/docs/runtime.md ${PROJECT_SOURCE_DIR}/docs/recordings.md ${PROJECT_SOURCE_DIR}/docs/projects.md
  ${PROJECT_SOURCE_DIR}/docs/calibration.md ${PROJECT_SOURCE_DIR}/docs/registration.md ${PROJECT_SOURCE_DIR}/docs/forest.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tofworkbench)

# Icons: the SVG as it is, and PNGs in the usual hicolor sizes rendered from it.
set(TOF_ICON_SVG ${PROJECT_SOURCE_DIR}/resources/icons/tofworkbench.svg)
install(FILES ${TOF_ICON_SVG} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
find_program(TOF_RSVG_CONVERT rsvg-convert)
if(NOT TOF_RSVG_CONVERT)
  message(FATAL_ERROR "rsvg-convert not found (Debian: librsvg2-bin); run scripts/install-deps.sh")
endif()
set(TOF_ICON_PNGS "")
foreach(size 16 22 24 32 48 64 128 256 512)
  set(png ${CMAKE_BINARY_DIR}/icons/${size}x${size}/tofworkbench.png)
  add_custom_command(OUTPUT ${png}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/icons/${size}x${size}
    COMMAND ${TOF_RSVG_CONVERT} -w ${size} -h ${size} -o ${png} ${TOF_ICON_SVG}
    DEPENDS ${TOF_ICON_SVG} VERBATIM)
  list(APPEND TOF_ICON_PNGS ${png})
  install(FILES ${png} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
endforeach()
add_custom_target(tof_icons ALL DEPENDS ${TOF_ICON_PNGS})

# Man pages from the programs' own --help, through help2man (cmake/tof_man_pages.sh): one for
# each program and one per tofcli command, so a new command or option is documented by the
# next build.
find_program(TOF_HELP2MAN help2man)
if(NOT TOF_HELP2MAN)
  message(FATAL_ERROR "help2man not found (Debian: help2man); run scripts/install-deps.sh")
endif()
set(TOF_MAN_DIR ${CMAKE_BINARY_DIR}/man/man1)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/man1.stamp
  COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/tof_man_pages.sh ${TOF_MAN_DIR} ${PROJECT_VERSION}
    $<TARGET_FILE:tofcli> $<TARGET_FILE:tofworkbench>
  # Installed compressed (Debian policy 12.1); -n keeps name and time out, so the same pages give
  # the same bytes. The .1 files stay beside them for `man -l`.
  COMMAND find ${TOF_MAN_DIR} -name "*.1" -exec gzip -9nkf {} +
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/man/man1.stamp
  DEPENDS tofcli tofworkbench ${PROJECT_SOURCE_DIR}/cmake/tof_man_pages.sh
  COMMENT "Man pages from tofcli --help and tofworkbench --help" VERBATIM)
add_custom_target(tof_man_pages ALL DEPENDS ${CMAKE_BINARY_DIR}/man/man1.stamp)
install(DIRECTORY ${TOF_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1.gz")

# The licence as Debian's machine-readable copyright file (copyright-format 1.0), made from the
# repository's LICENSE (cmake/TofProjectInfo.cmake): the text after its title line, one space in,
# blank lines as " .".
include(TofProjectInfo)
string(FIND "${TOF_LICENSE_TEXT}" "\n" _tof_title_end)  # (REGEX REPLACE's "^" would match every line)
string(SUBSTRING "${TOF_LICENSE_TEXT}" ${_tof_title_end} -1 _tof_licence_body)
string(STRIP "${_tof_licence_body}" _tof_licence_body)
string(REGEX REPLACE "\n\n" "\n.\n" _tof_licence_body "${_tof_licence_body}")
string(REGEX REPLACE "\n" "\n " _tof_licence_body " ${_tof_licence_body}")
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/doc/copyright CONTENT
"Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: ToF Workbench
Upstream-Contact: @TOF_PACKAGE_CONTACT@

Files: *
Copyright: @TOF_COPYRIGHT@
License: @TOF_LICENSE@

License: @TOF_LICENSE@
@_tof_licence_body@
" @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/doc/copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tofworkbench)

# The runtime library (runtime/, docs/runtime.md) with its headers and a CMake package:
# find_package(ToFWorkbench) gives ToF::runtime. Its own component, so that a consumer's test can
# install just it (cmake --install BUILD --component runtime; tests/runtime/install_example_test.sh).
include(CMakePackageConfigHelpers)
set(TOF_CMAKE_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ToFWorkbench)
install(TARGETS tof_runtime EXPORT ToFWorkbenchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/runtime/include/tof/runtime.hpp ${PROJECT_SOURCE_DIR}/runtime/include/tof/runtime.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tof COMPONENT runtime)
install(EXPORT ToFWorkbenchTargets NAMESPACE ToF:: DESTINATION ${TOF_CMAKE_PACKAGE_DIR} COMPONENT runtime)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ToFWorkbenchConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/ToFWorkbenchConfig.cmake INSTALL_DESTINATION ${TOF_CMAKE_PACKAGE_DIR})
# 0.x: a consumer built against 0.1 takes any 0.1.y (SameMinorVersion), not 0.2.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/ToFWorkbenchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/ToFWorkbenchConfig.cmake ${CMAKE_BINARY_DIR}/cmake/ToFWorkbenchConfigVersion.cmake
  DESTINATION ${TOF_CMAKE_PACKAGE_DIR} COMPONENT runtime)
