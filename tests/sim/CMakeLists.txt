# sim/: the simulated tool's still periods and sensor errors against their known truth.
add_executable(sim_still_tests sim_still_test.cpp sensor_errors_test.cpp)
target_link_libraries(sim_still_tests PRIVATE mwd_sim mwd::core GTest::gtest_main)
gtest_discover_tests(sim_still_tests TEST_PREFIX "sim.model." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
