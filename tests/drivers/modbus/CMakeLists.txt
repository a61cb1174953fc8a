# Modbus-RTU link tests.
#  unit:        register map, CRC, line timing and rate limit, settings, the link without a tool
#  integration: the link on real ptys: against mwd-sim (libmodbus on both ends),
#               against pymodbus as master and as slave, mbpoll, and the faults.

add_executable(rtu_unit_tests
  rtu_timing_test.cpp
  rtu_register_map_test.cpp
  rtu_link_config_test.cpp
  rtu_link_test.cpp
)
target_link_libraries(rtu_unit_tests PRIVATE mwd_rtu_link PkgConfig::libmodbus GTest::gtest_main)
gtest_discover_tests(rtu_unit_tests TEST_PREFIX "rtu." PROPERTIES LABELS unit TIMEOUT 30 DISCOVERY_TIMEOUT 60)

add_executable(rtu_pty_tests rtu_link_pty_test.cpp)
target_link_libraries(rtu_pty_tests PRIVATE mwd_rtu_link GTest::gtest_main)
gtest_discover_tests(rtu_pty_tests TEST_PREFIX "rtu." PROPERTIES LABELS integration TIMEOUT 30 DISCOVERY_TIMEOUT 60)

# The probe the scripted tests drive: open the link, poll, print frames and counters.
add_executable(mwd-rtu-probe rtu_probe.cpp)
target_link_libraries(mwd-rtu-probe PRIVATE mwd_rtu_link)

# Debian's python3 carries python3-pymodbus and python3-serial; a python3
# earlier on PATH (pyenv, a venv) may not.
find_program(MWD_RTU_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MWD_RTU_PYTHON)
  find_program(MWD_RTU_PYTHON NAMES python3 REQUIRED)
endif()

set(MWD_RTU_CASES
  sim_truth sim_truth_unpipelined sim_holding_registers sim_on_device rate_refused rs485_on_pty mbpoll pymodbus_master pymodbus_slave
  fault_tool_silent fault_tool_restart fault_pty_reopen fault_crc fault_noise fault_exception)
foreach(case IN LISTS MWD_RTU_CASES)
  add_test(NAME rtu.e2e.${case}
           COMMAND ${MWD_RTU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rtu_integration_test.py ${case}
                   --sim $<TARGET_FILE:mwd-sim> --probe $<TARGET_FILE:mwd-rtu-probe>
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(rtu.e2e.${case} PROPERTIES LABELS integration TIMEOUT 60)
endforeach()
