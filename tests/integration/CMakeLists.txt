# The daemon as a whole, run as a user (or systemd) would run it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(t daemon_clients daemon_restart daemon_wits)
  add_test(NAME integration.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.py --mwdd $<TARGET_FILE:mwdd>)
  set_tests_properties(integration.${t} PROPERTIES LABELS integration TIMEOUT 180)
endforeach()

add_test(NAME integration.mwdd_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mwdd_cli_test.sh $<TARGET_FILE:mwdd> ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(integration.mwdd_cli PROPERTIES LABELS integration TIMEOUT 60)

# End to end against mwd-sim over Modbus-RTU on a pty (the vcan variant runs
# the same script on vcan, natively or in User-Mode Linux: tests/drivers/can).
add_test(NAME integration.daemon_e2e_rtu
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_e2e_test.py --link rtu
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl> --mwd-sim $<TARGET_FILE:mwd-sim>)
set_tests_properties(integration.daemon_e2e_rtu PROPERTIES LABELS integration TIMEOUT 180)

if(NOT MWD_SANITIZE)  # ASan binaries do not start inside User-Mode Linux
  set(e2e_env "MWD_E2E=${CMAKE_CURRENT_SOURCE_DIR}/daemon_e2e_test.py MWDD=$<TARGET_FILE:mwdd> MWDCTL=$<TARGET_FILE:mwdctl>")
  add_test(NAME vcan.daemon_e2e
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/drivers/can/vcan_run.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/daemon_vcan_check.sh 400)
  set_tests_properties(vcan.daemon_e2e PROPERTIES
    LABELS "integration;vcan" TIMEOUT 420 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
    ENVIRONMENT "MWD_SIM=$<TARGET_FILE:mwd-sim>;CAN_PROBE=$<TARGET_FILE:can_link_probe>;MWD_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/vcan_daemon;MWD_GUEST_ENV=${e2e_env};MWDD=$<TARGET_FILE:mwdd>;MWDCTL=$<TARGET_FILE:mwdctl>;MWD_E2E=${CMAKE_CURRENT_SOURCE_DIR}/daemon_e2e_test.py")
endif()

# Station surveys, the vector model and QC through the whole daemon (issue: beyond the seed).
add_test(NAME integration.daemon_surveys
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_survey_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl> --mwd-sim $<TARGET_FILE:mwd-sim>)
set_tests_properties(integration.daemon_surveys PROPERTIES LABELS integration TIMEOUT 240)

# The state directory failing under a running mwdd (issue 11, part 5): past
# RLIMIT_FSIZE (any user), and full, read-only and removed (root: tmpfs and
# bind mounts; skipped otherwise).
add_test(NAME integration.daemon_state_fsize
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_state_faults_test.py --fault fsize
                 --mwdd $<TARGET_FILE:mwdd>)
set_tests_properties(integration.daemon_state_fsize PROPERTIES LABELS integration TIMEOUT 60)
add_test(NAME integration.daemon_state_faults
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_state_faults_test.py --fault mounts
                 --mwdd $<TARGET_FILE:mwdd>)
set_tests_properties(integration.daemon_state_faults PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)

# The wall clock stepped back an hour and forward a day for mwdd alone (libfaketime).
add_test(NAME integration.daemon_clock_jump
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_clock_jump_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl>)
set_tests_properties(integration.daemon_clock_jump PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)

# A live run recorded by mwdd and replayed by mwdctl replay gives the same
# FIT, VECTOR, STATION and SURVEY lines (Modbus-RTU here; CAN in the vcan
# check, tests/integration/daemon_vcan_check.sh).
add_test(NAME integration.daemon_replay_rtu
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_replay_test.py --link rtu
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl> --mwd-sim $<TARGET_FILE:mwd-sim>)
set_tests_properties(integration.daemon_replay_rtu PROPERTIES LABELS integration TIMEOUT 180)

# The recorder under a running mwdd: rotation and retention; a full file
# system (root: a tmpfs) stops and resumes recording without stopping mwdd.
add_test(NAME integration.daemon_record
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_record_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl>)
set_tests_properties(integration.daemon_record PROPERTIES LABELS integration TIMEOUT 120)

# A recording played into mwdd ([link] kind = "replay"), marked as replay everywhere.
# The PLC check reads with Debian's python3-pymodbus, which is in /usr/bin/python3.
set(MWD_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with python3-pymodbus")
add_test(NAME integration.daemon_replay_link
         COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_replay_link_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl>)
set_tests_properties(integration.daemon_replay_link PROPERTIES LABELS integration TIMEOUT 120)

# Display protocol 1.2: "state" and "surveys" against the running daemon.
add_test(NAME integration.daemon_protocol12
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_protocol12_test.py --mwdd $<TARGET_FILE:mwdd>)
set_tests_properties(integration.daemon_protocol12 PROPERTIES LABELS integration TIMEOUT 120)

# A tool calibrated through mwdd's own tools: mwd-sim's stand mode with the
# sensors' own errors and temperature, mwdctl stand-capture through mwdd,
# calibrate-tool, mwdd with the calibration file; live surveys equal apply's.
add_test(NAME integration.stand_calibration
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stand_calibration_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl> --mwd-sim $<TARGET_FILE:mwd-sim>)
set_tests_properties(integration.stand_calibration PROPERTIES LABELS integration TIMEOUT 300)

# mwdctl stand-capture in tmux, typed into as a stand operator would.
add_test(NAME integration.stand_capture_tmux
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stand_capture_tmux_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl> --mwd-sim $<TARGET_FILE:mwd-sim>)
set_tests_properties(integration.stand_capture_tmux PROPERTIES LABELS integration TIMEOUT 120)

# A saved fit belongs to its calibration: dropped, with a journal line, when
# mwdd restarts under another; restored under the same.
add_test(NAME integration.calibration_change
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/calibration_change_test.py
                 --mwdd $<TARGET_FILE:mwdd> --mwdctl $<TARGET_FILE:mwdctl>)
set_tests_properties(integration.calibration_change PROPERTIES LABELS integration TIMEOUT 120)
