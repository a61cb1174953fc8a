# daemon/base/: what mwdd's servers and its client programs share.
add_executable(daemon_base_tests outbound_buffer_test.cpp small_file_test.cpp private_file_test.cpp
                                 calibration_file_test.cpp)
target_link_libraries(daemon_base_tests PRIVATE mwd_daemon_base mwd_calibration_file GTest::gtest_main)
target_compile_definitions(daemon_base_tests
                           PRIVATE MWD_EXAMPLE_CALIBRATION="${PROJECT_SOURCE_DIR}/config/tool-calibration.example.cal")
gtest_discover_tests(daemon_base_tests TEST_PREFIX daemon.base. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

mwd_add_fuzzer(fuzz_calibration_file SOURCES fuzz_calibration_file.cpp LIBS mwd_calibration_file
               SEEDS ${PROJECT_SOURCE_DIR}/config/tool-calibration.example.cal)
