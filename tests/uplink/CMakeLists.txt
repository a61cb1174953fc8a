# mwd-uplink against Debian's mosquitto broker and mosquitto_sub, with mwdd
# on the simulated link (tests/uplink/uplink_harness.py).
set(uplink_args --mwdd $<TARGET_FILE:mwdd> --mwd-uplink $<TARGET_FILE:mwd-uplink>)

# 500 surveys through 5 broker restarts, 2 SIGKILLs of mwd-uplink and 1 of mwdd.
add_test(NAME uplink.faults COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_faults_test.py ${uplink_args})
set_tests_properties(uplink.faults PROPERTIES LABELS integration TIMEOUT 240)


# Three rigs (mwdd + mwd-uplink each) on one broker, seen with mwdctl uplink-watch: --once --json, the
# table, and the live view in tmux, where a SIGKILLed mwd-uplink's row turns OFFLINE by the last will.
add_test(NAME uplink.three_rigs COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_three_rigs_test.py
         --mwdctl $<TARGET_FILE:mwdctl> ${uplink_args})
set_tests_properties(uplink.three_rigs PROPERTIES LABELS integration TIMEOUT 90)

# 100,000 records in mwdd's log while the broker is down; the whole backlog
# arrives once it is up (message ids wrap past 65535 on the way); prints the drain rate.
# Under the sanitizers (which look for memory errors, not at scale) 20,000
# records: the same paths in a quarter of the time.
if(MWD_SANITIZE)
  set(uplink_backlog_records 20000)
else()
  set(uplink_backlog_records 100000)
endif()
add_test(NAME uplink.backlog COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_backlog_test.py ${uplink_args}
         --records ${uplink_backlog_records})
set_tests_properties(uplink.backlog PROPERTIES LABELS integration TIMEOUT 300)

# The pure parts: acknowledgement window, cursor file, topics, configuration.
add_executable(uplink_unit_tests uplink_unit_test.cpp display_link_test.cpp)
target_link_libraries(uplink_unit_tests PRIVATE mwd_uplink_lib GTest::gtest_main)
gtest_discover_tests(uplink_unit_tests TEST_PREFIX "uplink." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# TLS with a CA and certificates made by openssl in the test: the good
# configuration publishes; a wrong CA, an expired certificate, a wrong server
# name and a wrong password are refused with one clear line per attempt.
add_test(NAME uplink.tls COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_tls_test.py ${uplink_args})
set_tests_properties(uplink.tls PROPERTIES LABELS integration TIMEOUT 120)


# Fake brokers: garbage, a CONNACK whose properties make libmosquitto abort
# (the worker is started again), a CONNACK cut short, no PUBACK ever, PUBACKs
# with reason 0x87 and for unknown ids, PUBACKs for the first three surveys only.
add_test(NAME uplink.hostile COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_hostile_test.py ${uplink_args})
set_tests_properties(uplink.hostile PROPERTIES LABELS integration TIMEOUT 120)

# --check-config names the key and the reason for each bad configuration.
add_test(NAME uplink.bad_config COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_bad_config_test.py
         --mwd-uplink $<TARGET_FILE:mwd-uplink>)
set_tests_properties(uplink.bad_config PROPERTIES LABELS integration TIMEOUT 60)
