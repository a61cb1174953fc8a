# The PLC register server: unit tests of the map, the request checks and the
# frame buffering; integration tests with independent Modbus clients
# (pymodbus, mbpoll) against plc_server_probe (the server on an EventLoop fed
# by a fake frame source) and, once wired, the daemon.
add_executable(plc_unit_tests
  register_map_test.cpp
  modbus_request_test.cpp
  mbap_framer_test.cpp
  rtu_framer_test.cpp
  plc_config_test.cpp
  peer_policy_test.cpp
)
target_link_libraries(plc_unit_tests PRIVATE mwdd_plc GTest::gtest_main)
gtest_discover_tests(plc_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(plc_server_probe plc_server_probe.cpp)
target_link_libraries(plc_server_probe PRIVATE mwdd_plc)

# pymodbus is Debian's (python3-pymodbus) and lives in /usr/bin/python3.
set(MWD_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with python3-pymodbus")
foreach(t plc_tcp plc_robustness plc_rtu plc_listening plc_hostile plc_rtu_hostile)
  add_test(NAME integration.${t}
           COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.py
                   --probe $<TARGET_FILE:plc_server_probe> --mwdd $<TARGET_FILE:mwdd>
                   --mwd-sim $<TARGET_FILE:mwd-sim>)
  set_tests_properties(integration.${t} PROPERTIES LABELS integration TIMEOUT 120)
endforeach()
# Twelve mixes of hostile peers against mwdd, about 45 s (docs/plc-registers.md, "Robustness").
set_tests_properties(integration.plc_hostile PROPERTIES TIMEOUT 300)

mwd_add_fuzzer(fuzz_plc_framing SOURCES fuzz_plc_framing.cpp ${MWD_PLC_FRAMING_SOURCES} LIBS mwdd_plc_headers)
