# mwd-uplink against Debian's mosquitto broker and mosquitto_sub, with mwdd
# on the simulated link (tests/uplink/uplink_harness.py).
set(uplink_args --mwdd $<TARGET_FILE:mwdd> --mwd-uplink $<TARGET_FILE:mwd-uplink>)

# 500 surveys through 5 broker restarts, 2 SIGKILLs of mwd-uplink and 1 of mwdd.
add_test(NAME uplink.faults COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uplink_faults_test.py ${uplink_args})
set_tests_properties(uplink.faults PROPERTIES LABELS integration TIMEOUT 240)
