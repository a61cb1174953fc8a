# daemon/base/: what mwdd's servers and its client programs share.
add_executable(daemon_base_tests outbound_buffer_test.cpp small_file_test.cpp private_file_test.cpp)
target_link_libraries(daemon_base_tests PRIVATE mwd_daemon_base GTest::gtest_main)
gtest_discover_tests(daemon_base_tests TEST_PREFIX daemon.base. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
