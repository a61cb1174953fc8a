# mwd-sim's still options as a user gives them.
add_test(NAME sim.cli_still_options
         COMMAND ${CMAKE_COMMAND} -E env MWD_SIM=$<TARGET_FILE:mwd-sim>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/mwd_sim_still_options_test.sh)
set_tests_properties(sim.cli_still_options PROPERTIES LABELS unit TIMEOUT 60)
