# The daemon's pieces, unit by unit.
add_executable(daemon_unit_tests
  display_command_test.cpp
  display_server_test.cpp
  display_protocol_test.cpp
  fit_state_test.cpp
  daemon_config_test.cpp
  resolved_config_test.cpp
  wits_record_test.cpp
  station_survey_output_test.cpp
  survey_store_test.cpp
  calibration_in_force_test.cpp
  raw_average_test.cpp
)
target_link_libraries(daemon_unit_tests PRIVATE mwdd_lib mwdctl_lib mwd_test_support GTest::gtest_main)
gtest_discover_tests(daemon_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The pipeline's threads and what they share: the SPSC ring, the snapshot's
# seqlock, the pipeline itself. Also run under ThreadSanitizer (label threads:
# the tsan preset builds and runs only this).
add_executable(daemon_thread_tests spsc_ring_test.cpp snapshot_test.cpp pipeline_test.cpp)
target_link_libraries(daemon_thread_tests PRIVATE mwdd_pipeline GTest::gtest_main)
gtest_discover_tests(daemon_thread_tests TEST_PREFIX "daemon." PROPERTIES LABELS threads DISCOVERY_TIMEOUT 60)

# The pipeline's per-frame path allocates nothing. Allocation counting
# replaces the global operator new: its own binary.
add_executable(pipeline_allocation_tests pipeline_allocation_test.cpp)
target_link_libraries(pipeline_allocation_tests PRIVATE mwdd_pipeline GTest::gtest_main)
gtest_discover_tests(pipeline_allocation_tests TEST_PREFIX "daemon." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

mwd_add_fuzzer(fuzz_display_command SOURCES fuzz_display_command.cpp LIBS mwdd_lib)
mwd_add_fuzzer(fuzz_fit_state SOURCES fuzz_fit_state.cpp LIBS mwdd_lib)

# daemon/base/: the base the daemon's servers and its client programs share.
add_subdirectory(base)

# daemon/plc/: the PLC register server.
add_subdirectory(plc)
