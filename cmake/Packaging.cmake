# Install rules for the service around the binaries (systemd units, sysusers,
# udev rule, default configuration, documentation) and the Debian package:
#     cpack -G DEB --config build/release/CPackConfig.cmake -B build/release/package
# The binaries' own install(TARGETS) rules are in daemon/, tools/, web/ and uplink/.
#
# The package is laid out for Debian 12: binaries under /usr (the packaging
# prefix), systemd and udev files in the directories Debian's systemd and udev
# read, the configuration in /etc/mwdd (mwdd), /etc/mwd-web (mwd-web) and
# /etc/mwd-uplink (mwd-uplink). These system directories are absolute,
# so `cmake --install` with a non-system prefix still needs DESTDIR to stage them.
include(GNUInstallDirs)

set(MWD_SYSTEMD_UNIT_DIR "/lib/systemd/system" CACHE PATH "systemd system unit directory")
set(MWD_SYSUSERS_DIR "/usr/lib/sysusers.d" CACHE PATH "sysusers.d directory")
set(MWD_MODULES_LOAD_DIR "/usr/lib/modules-load.d" CACHE PATH "modules-load.d directory")
set(MWD_UDEV_RULES_DIR "/lib/udev/rules.d" CACHE PATH "udev rules directory")
set(MWD_CONFIG_DIR "/etc/mwdd" CACHE PATH "mwdd configuration directory")
set(MWD_WEB_CONFIG_DIR "/etc/mwd-web" CACHE PATH "mwd-web configuration directory")
set(MWD_UPLINK_CONFIG_DIR "/etc/mwd-uplink" CACHE PATH "mwd-uplink configuration directory")
# The project's own address (the one its commits carry). lintian refuses a
# host that is no domain name (bogus-mail-host: "localhost" was one).
set(_mwd_maintainer "mwdd maintainers <maintainers@users.noreply.mwdd.example>")
if(MWD_PACKAGE_MAINTAINER STREQUAL "mwdd maintainers <mwdd@localhost>")  # the old default, cached in older build trees
  set(MWD_PACKAGE_MAINTAINER "${_mwd_maintainer}" CACHE STRING "" FORCE)
endif()
set(MWD_PACKAGE_MAINTAINER "${_mwd_maintainer}"
    CACHE STRING "Maintainer field of the .deb (cmake/debian/changelog is signed with the same)")

set(_mwd_systemd ${PROJECT_SOURCE_DIR}/systemd)
set(_mwd_debian ${PROJECT_SOURCE_DIR}/cmake/debian)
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
install(FILES ${_mwd_systemd}/mwdd.service ${_mwd_systemd}/mwdd-plc.socket ${_mwd_systemd}/mwd-web.service
              ${_mwd_systemd}/mwd-uplink.service
        DESTINATION ${MWD_SYSTEMD_UNIT_DIR})
install(FILES ${_mwd_systemd}/mwdd.sysusers DESTINATION ${MWD_SYSUSERS_DIR} RENAME mwdd.conf)
install(FILES ${_mwd_systemd}/mwdd-modules.conf DESTINATION ${MWD_MODULES_LOAD_DIR} RENAME mwdd.conf)
install(FILES ${_mwd_systemd}/60-mwdd-serial.rules DESTINATION ${MWD_UDEV_RULES_DIR})

# Configuration (conffiles in the package). mwd-web's is the file as written;
# its command token (/etc/mwd-web/token) is made by postinst, not shipped.
# mwd-uplink's is the file as written too, with [site] rig and well commented
# out: the technician sets them before enabling the service. Its broker
# password file (/etc/mwd-uplink/password) is made empty by postinst, not
# shipped: the technician writes the password into it.
install(FILES ${_mwd_pkg}/mwdd.toml DESTINATION ${MWD_CONFIG_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/mwd-web.toml DESTINATION ${MWD_WEB_CONFIG_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/mwd-uplink.toml DESTINATION ${MWD_UPLINK_CONFIG_DIR})

# Documentation and examples: /usr/share/doc/mwdd (every docs/*.md, and the
# pictures they show, docs/*.png, such as mwd-web's screenshots).
file(GLOB _mwd_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md ${PROJECT_SOURCE_DIR}/docs/*.png)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${_mwd_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian's files: the machine-readable copyright file and the Debian changelog
# (gzip -9n: no name or time stamp in it, so the package builds reproducibly).
install(FILES ${_mwd_debian}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
find_program(MWD_GZIP gzip REQUIRED)
set(_mwd_gz_outputs)
# mwd_gzip_file(SRC DST): DST is SRC compressed with gzip -9n, made at build time.
function(mwd_gzip_file src dst)
  get_filename_component(_dir ${dst} DIRECTORY)
  string(REGEX REPLACE "\\.gz$" "" _plain ${dst})
  add_custom_command(OUTPUT ${dst}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${_dir}
                     COMMAND ${CMAKE_COMMAND} -E copy ${src} ${_plain}
                     COMMAND ${MWD_GZIP} -9nf ${_plain}
                     DEPENDS ${src} VERBATIM)
  set(_mwd_gz_outputs ${_mwd_gz_outputs} ${dst} PARENT_SCOPE)
endfunction()
mwd_gzip_file(${_mwd_debian}/changelog ${_mwd_pkg}/doc/changelog.Debian.gz)
install(FILES ${_mwd_pkg}/doc/changelog.Debian.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Manual pages: man/NAME.SECTION (man(7) source, no tool needed to build it)
# with the version filled in, compressed, in /usr/share/man/manSECTION.
file(GLOB _mwd_man_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/man/*.[1-8])
set(MWD_VERSION ${PROJECT_VERSION})
foreach(_page IN LISTS _mwd_man_pages)
  get_filename_component(_name ${_page} NAME)
  string(REGEX MATCH "[1-8]$" _section ${_name})
  configure_file(${_page} ${_mwd_pkg}/man/src/${_name} @ONLY)
  mwd_gzip_file(${_mwd_pkg}/man/src/${_name} ${_mwd_pkg}/man/man${_section}/${_name}.gz)
  install(FILES ${_mwd_pkg}/man/man${_section}/${_name}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${_section})
endforeach()

# lintian's overrides for this package, each with the reason it does not apply.
install(FILES ${_mwd_debian}/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME mwdd)
add_custom_target(mwd_package_files ALL DEPENDS ${_mwd_gz_outputs})

file(GLOB _mwd_config_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/examples/*.toml)
install(FILES ${_mwd_config_examples} ${_mwd_systemd}/80-mwdd-can.network DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES ${_mwd_systemd}/61-mwd-tool.rules.example DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        RENAME 61-mwd-tool.rules)

# ---- CPack: the Debian package ------------------------------------------------
set(CPACK_PACKAGE_NAME mwdd)
set(CPACK_PACKAGE_VENDOR "mwdd")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "MWD survey service with magnetic-interference compensation")
# Each line becomes a line of the control file's extended description, after
# one space: at most 79 characters there (lintian: extended-description-line-too-long).
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "mwdd reads a measurement-while-drilling tool's accelerometers and\n"
    "fluxgates over Modbus-RTU or CAN, computes inclination, azimuth and\n"
    "toolface for every frame, and corrects the azimuth for drill-string\n"
    "magnetic interference by refitting an error model over each full\n"
    "rotation of the tool.\n"
    ".\n"
    "This package contains the mwdd service (systemd, hardened), the mwdctl\n"
    "display and offline-fit client, the mwd-sim simulated tool, mwd-web,\n"
    "the rig-floor display page served over HTTP or HTTPS and a WebSocket,\n"
    "and mwd-uplink, which publishes the station surveys, fits and QC to an\n"
    "MQTT broker with store-and-forward (each its own hardened service, not\n"
    "enabled on installation).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES TRUE)
set(CPACK_GENERATOR DEB)
set(CPACK_SOURCE_GENERATOR "")

set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${MWD_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # mwdd_0.1.0-1_amd64.deb
# postinst creates the user with systemd-sysusers, as dh_installsysusers does
# (and with the dependency it adds); deb-systemd-helper and deb-systemd-invoke
# are in init-system-helpers, which is Essential.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd | systemd-standalone-sysusers | systemd-sysusers")
find_program(MWD_DPKG_SHLIBDEPS dpkg-shlibdeps)
find_program(MWD_FILE_PROGRAM file)
if(MWD_DPKG_SHLIBDEPS AND MWD_FILE_PROGRAM)
  # libc6, libstdc++6, libmodbus5, libsystemd0, libssl3, libmosquitto1 ... with their versions (dpkg-dev, file).
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  message(STATUS "Packaging: dpkg-shlibdeps or file not found; the .deb lists its library dependencies by hand")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, libmodbus5 (>= 3.1.6), libsystemd0, libgeographiclib23, libssl3, libmosquitto1")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils")

# conffiles: dpkg keeps the technician's edits of /etc/mwdd/mwdd.toml,
# /etc/mwd-web/mwd-web.toml and /etc/mwd-uplink/mwd-uplink.toml on upgrade.
file(WRITE ${_mwd_pkg}/debian/conffiles
     "${MWD_CONFIG_DIR}/mwdd.toml\n${MWD_WEB_CONFIG_DIR}/mwd-web.toml\n${MWD_UPLINK_CONFIG_DIR}/mwd-uplink.toml\n")
file(COPY ${_mwd_debian}/postinst ${_mwd_debian}/prerm ${_mwd_debian}/postrm DESTINATION ${_mwd_pkg}/debian)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_mwd_debian}/postinst ${_mwd_debian}/prerm ${_mwd_debian}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_mwd_pkg}/debian/conffiles ${_mwd_pkg}/debian/postinst ${_mwd_pkg}/debian/prerm ${_mwd_pkg}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)

include(CPack)
