# The installed .deb under a real systemd (PID 1 of a User-Mode Linux guest
# with its own root image from Debian's packages): systemd_guest.sh. Needs the
# package (fixture mwd_package) and, for the first run, root and Debian's
# archive to build the cached image (/var/cache/mwdd-test/systemd-guest).
# Warm: about 3 minutes; cold: about 4 more to build the image.
add_test(NAME package.systemd_guest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/systemd_guest.sh ${MWD_PACKAGE_TEST_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(package.systemd_guest PROPERTIES
  LABELS "package;systemd-guest"
  TIMEOUT 1200
  FIXTURES_REQUIRED mwd_package
  SKIP_RETURN_CODE 77  # this machine cannot build or boot the guest (systemd_guest.sh says why)
  ENVIRONMENT "MWD_GUEST_TIMEOUT=540")
