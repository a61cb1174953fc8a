# mwdctl: its pieces (CSV tables, the field command), and its commands run
# as a user runs them.
add_executable(mwdctl_tests csv_table_test.cpp paper_table1_test.cpp field_command_test.cpp calibrate_tool_test.cpp)
target_link_libraries(mwdctl_tests PRIVATE mwdctl_lib GTest::gtest_main)
target_compile_definitions(mwdctl_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(mwdctl_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# uplink-watch's table: folding messages, rows, JSON; no broker.
add_executable(uplink_watch_tests uplink_watch_test.cpp)
target_link_libraries(uplink_watch_tests PRIVATE mwdctl_uplink_watch GTest::gtest_main)
gtest_discover_tests(uplink_watch_tests TEST_PREFIX cli.uplink_watch. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

foreach(cmd fit field vector)
  add_test(NAME cli.mwdctl_${cmd}
           COMMAND ${CMAKE_COMMAND} -E env MWDCTL=$<TARGET_FILE:mwdctl> DATA=${MWD_DATA_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/mwdctl_${cmd}_test.sh)
  set_tests_properties(cli.mwdctl_${cmd} PROPERTIES LABELS unit)
endforeach()
