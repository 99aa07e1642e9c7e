# The project's licence and contact, for everything that names them: the generated build-info
# header (Help > About, tofcli --version), the .deb's Maintainer field and its copyright file.
#   TOF_LICENSE       the SPDX id, from LICENSE's first line ("BSD-3-Clause License")
#   TOF_COPYRIGHT     the holders, from LICENSE's "Copyright (c) ..." line
#   TOF_PACKAGE_CONTACT  cache variable: who answers for the package (Debian's Maintainer field,
#                        the copyright file's Upstream-Contact); a distributor sets their own
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/LICENSE)
file(STRINGS ${PROJECT_SOURCE_DIR}/LICENSE _tof_licence_lines LIMIT_COUNT 1)
string(REGEX REPLACE " License$" "" TOF_LICENSE "${_tof_licence_lines}")
file(READ ${PROJECT_SOURCE_DIR}/LICENSE TOF_LICENSE_TEXT)
if(NOT TOF_LICENSE MATCHES "^[A-Za-z0-9.+-]+$" OR NOT TOF_LICENSE_TEXT MATCHES "Copyright \\(c\\) ([^\n]+)")
  message(FATAL_ERROR "LICENSE must start with '<SPDX id> License' and have a 'Copyright (c) ...' line")
endif()
set(TOF_COPYRIGHT "${CMAKE_MATCH_1}")
set(TOF_PACKAGE_CONTACT "ToF Workbench maintainers <maintainers@tofworkbench.org>" CACHE STRING
  "The package's maintainer, 'Name <address>' (Debian's Maintainer field)")
if(NOT TOF_PACKAGE_CONTACT MATCHES "^[^<>]+ <[^<>@ ]+@[^<>@ ]+\\.[^<>@ ]+>$")
  message(FATAL_ERROR "TOF_PACKAGE_CONTACT must read 'Name <user@domain>', not '${TOF_PACKAGE_CONTACT}'")
endif()
