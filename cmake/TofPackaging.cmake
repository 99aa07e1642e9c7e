# CPack: one Debian package of everything TofInstall.cmake installs, under /usr.
#   cpack --config build/ci/CPackConfig.cmake   (or scripts/setup.sh package)
# writes build/ci/package/tofworkbench_VERSION_ARCH.deb. Its Depends line is computed by
# dpkg-shlibdeps from the installed binaries and the PCL module, not written by hand.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tofworkbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "ToF Workbench")
# Maintainer: TOF_PACKAGE_CONTACT (cmake/TofProjectInfo.cmake), e.g. -DTOF_PACKAGE_CONTACT="Jane Doe <jane@example.net>".
include(TofProjectInfo)
set(CPACK_PACKAGE_CONTACT "${TOF_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Label Time-of-Flight and colour recordings and train per-pixel random forests")
set(CPACK_PACKAGE_DESCRIPTION
  "A desktop workbench (tofworkbench) and a command line (tofcli) for Time-of-Flight and colour recordings: import, calibrate the rig, register colour onto depth, paint labels, train and evaluate per-pixel random forests and apply them to recordings. With the runtime library libtof_runtime (C++ and C, CMake package ToFWorkbench) and the Python module tofworkbench, which apply a trained model to frames in other programs.")
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/package)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "bash-completion")
# The Python module (lib/python3/dist-packages/tofworkbench) needs NumPy when it is imported; the
# rest of the package does not, so it is recommended, not required. dpkg-shlibdeps finds the
# runtime library the module links in the package itself (RPATH $ORIGIN/../..).
# qt6-translations-l10n: Qt's own texts (standard buttons, file dialogs) in the user's language.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-numpy, qt6-translations-l10n")
include(CPack)
