# Station surveys: the still/command detector in core, against frames of
# known truth; mwd-sim's still periods, and the two together.
add_executable(station_tests station_detector_test.cpp)
target_link_libraries(station_tests PRIVATE mwd::core GTest::gtest_main)
gtest_discover_tests(station_tests TEST_PREFIX "station." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(sim_still_tests sim_still_test.cpp)
target_link_libraries(sim_still_tests PRIVATE mwd_sim_model mwd::core GTest::gtest_main)
gtest_discover_tests(sim_still_tests TEST_PREFIX "sim.model." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# mwd-sim's still options as a user gives them.
add_test(NAME sim.cli_still_options
         COMMAND ${CMAKE_COMMAND} -E env MWD_SIM=$<TARGET_FILE:mwd-sim>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/mwd_sim_still_options_test.sh)
set_tests_properties(sim.cli_still_options PROPERTIES LABELS unit TIMEOUT 60)
