# Install rules for the service around the binaries (systemd units, sysusers,
# udev rule, default configuration, documentation) and the Debian package:
#     cpack -G DEB --config build/release/CPackConfig.cmake -B build/release/package
# The binaries' own install(TARGETS) rules are in daemon/ and tools/.
#
# The package is laid out for Debian 12: binaries under /usr (the packaging
# prefix), systemd and udev files in the directories Debian's systemd and udev
# read, the configuration in /etc/mwdd. These system directories are absolute,
# so `cmake --install` with a non-system prefix still needs DESTDIR to stage them.
include(GNUInstallDirs)

set(MWD_SYSTEMD_UNIT_DIR "/lib/systemd/system" CACHE PATH "systemd system unit directory")
set(MWD_SYSUSERS_DIR "/usr/lib/sysusers.d" CACHE PATH "sysusers.d directory")
set(MWD_MODULES_LOAD_DIR "/usr/lib/modules-load.d" CACHE PATH "modules-load.d directory")
set(MWD_UDEV_RULES_DIR "/lib/udev/rules.d" CACHE PATH "udev rules directory")
set(MWD_CONFIG_DIR "/etc/mwdd" CACHE PATH "mwdd configuration directory")
set(MWD_PACKAGE_MAINTAINER "mwdd maintainers <mwdd@localhost>" CACHE STRING "Maintainer field of the .deb")

set(_mwd_systemd ${PROJECT_SOURCE_DIR}/systemd)
set(_mwd_pkg ${PROJECT_BINARY_DIR}/packaging)

# The installed /etc/mwdd/mwdd.toml is config/mwdd.toml with the display socket
# given to the group mwdd (the package creates it), so that operators in that
# group can run `mwdctl watch`; everything else is the file as written.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/mwdd.toml)
file(READ ${PROJECT_SOURCE_DIR}/config/mwdd.toml _mwd_config)
if(NOT _mwd_config MATCHES "\ngroup = \"mwdd\"")
  string(REGEX REPLACE "\ngroup = \"\"[^\n]*"
         "\ngroup = \"mwdd\"                # the package's group: its members can run `mwdctl watch`"
         _mwd_packaged "${_mwd_config}")
  if(_mwd_packaged STREQUAL _mwd_config)
    message(WARNING "Packaging: no 'group = \"\"' line in config/mwdd.toml to set to \"mwdd\"; "
                    "the packaged configuration keeps the file's [display] group (package.layout will fail)")
  endif()
  set(_mwd_config "${_mwd_packaged}")
endif()
if(EXISTS ${_mwd_pkg}/mwdd.toml)
  file(READ ${_mwd_pkg}/mwdd.toml _mwd_previous)
endif()
if(NOT "${_mwd_previous}" STREQUAL "${_mwd_config}")
  file(WRITE ${_mwd_pkg}/mwdd.toml "${_mwd_config}")
endif()

# systemd, udev, kernel modules.
install(FILES ${_mwd_systemd}/mwdd.service ${_mwd_systemd}/mwdd-plc.socket DESTINATION ${MWD_SYSTEMD_UNIT_DIR})
install(FILES ${_mwd_systemd}/mwdd.sysusers DESTINATION ${MWD_SYSUSERS_DIR} RENAME mwdd.conf)
install(FILES ${_mwd_systemd}/mwdd-modules.conf DESTINATION ${MWD_MODULES_LOAD_DIR} RENAME mwdd.conf)
install(FILES ${_mwd_systemd}/60-mwdd-serial.rules DESTINATION ${MWD_UDEV_RULES_DIR})

# Configuration (a conffile in the package).
install(FILES ${_mwd_pkg}/mwdd.toml DESTINATION ${MWD_CONFIG_DIR})

# Documentation and examples: /usr/share/doc/mwdd.
file(GLOB _mwd_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${_mwd_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(GLOB _mwd_config_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/examples/*.toml)
install(FILES ${_mwd_config_examples} ${_mwd_systemd}/80-mwdd-can.network DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES ${_mwd_systemd}/61-mwd-tool.rules.example DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        RENAME 61-mwd-tool.rules)

# ---- CPack: the Debian package ------------------------------------------------
set(CPACK_PACKAGE_NAME mwdd)
set(CPACK_PACKAGE_VENDOR "mwdd")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "MWD survey service with magnetic-interference compensation")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "mwdd reads a measurement-while-drilling tool's accelerometers and fluxgates over\n"
    "Modbus-RTU or CAN, computes inclination, azimuth and toolface for every frame and\n"
    "corrects the azimuth for drill-string magnetic interference by refitting an error\n"
    "model over each full rotation of the tool. Includes the mwdd service (systemd,\n"
    "hardened), the mwdctl display and offline-fit client, and the mwd-sim simulated tool.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES TRUE)
set(CPACK_GENERATOR DEB)
set(CPACK_SOURCE_GENERATOR "")

set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${MWD_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # mwdd_0.1.0-1_amd64.deb
# systemd-sysusers creates the user (postinst falls back to adduser).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd | systemd-standalone-sysusers | adduser")
find_program(MWD_DPKG_SHLIBDEPS dpkg-shlibdeps)
find_program(MWD_FILE_PROGRAM file)
if(MWD_DPKG_SHLIBDEPS AND MWD_FILE_PROGRAM)
  # libc6, libstdc++6, libmodbus5, libsystemd0 ... with their versions (dpkg-dev, file).
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  message(STATUS "Packaging: dpkg-shlibdeps or file not found; the .deb lists its library dependencies by hand")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, libmodbus5 (>= 3.1.6), libsystemd0, libgeographiclib23")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils")

# conffiles: dpkg keeps the technician's edits of /etc/mwdd/mwdd.toml on upgrade.
file(WRITE ${_mwd_pkg}/debian/conffiles "${MWD_CONFIG_DIR}/mwdd.toml\n")
file(COPY ${PROJECT_SOURCE_DIR}/cmake/debian/postinst ${PROJECT_SOURCE_DIR}/cmake/debian/prerm
          ${PROJECT_SOURCE_DIR}/cmake/debian/postrm DESTINATION ${_mwd_pkg}/debian)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/cmake/debian/postinst ${PROJECT_SOURCE_DIR}/cmake/debian/prerm
             ${PROJECT_SOURCE_DIR}/cmake/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_mwd_pkg}/debian/conffiles ${_mwd_pkg}/debian/postinst ${_mwd_pkg}/debian/prerm ${_mwd_pkg}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)

include(CPack)
