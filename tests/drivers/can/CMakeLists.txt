# SocketCAN link: unit tests of the wire code (label unit), end-to-end and
# fault tests on real vcan against mwd-sim with can-utils as an independent
# peer (label vcan, integration), and a libFuzzer target (fuzz preset).
add_executable(can_unit_tests
  can_codec_test.cpp
  sample_pairer_test.cpp
  can_config_test.cpp
  error_frame_test.cpp
  can_link_offline_test.cpp
)
target_link_libraries(can_unit_tests PRIVATE mwd_can_link GTest::gtest_main)
gtest_discover_tests(can_unit_tests TEST_PREFIX can. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# A small client of the link for the shell tests and the benchmark.
add_executable(can_link_probe can_link_probe.cpp)
target_link_libraries(can_link_probe PRIVATE mwd_can_link)

mwd_add_fuzzer(can_wire_fuzz SOURCES can_wire_fuzz.cpp LIBS mwd_can_wire)

# vcan tests: natively where the kernel has vcan, else inside User-Mode
# Linux. ASan binaries do not start under UML, so only plain builds run them.
if(NOT MWD_SANITIZE)
  # check name, then the ctest timeout (the guest gets 10 s less, so a hung
  # guest is reported by the harness rather than killed by ctest).
  # Generous bounds: they catch a hung guest; on a loaded machine UML runs at a fraction of its speed.
  foreach(check_timeout end_to_end:200 faults:300)
    string(REPLACE ":" ";" parts ${check_timeout})
    list(GET parts 0 check)
    list(GET parts 1 timeout)
    math(EXPR guest_timeout "${timeout} - 10")
    add_test(NAME vcan.${check}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/vcan_${check}.sh
                     ${guest_timeout})
    set_tests_properties(vcan.${check} PROPERTIES
      LABELS "integration;vcan"
      TIMEOUT ${timeout}
      RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77  # no vcan can be made on this host at all (vcan_run.sh says why)
      ENVIRONMENT "MWD_SIM=$<TARGET_FILE:mwd-sim>;CAN_PROBE=$<TARGET_FILE:can_link_probe>;MWD_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/vcan_${check}")
  endforeach()
endif()
