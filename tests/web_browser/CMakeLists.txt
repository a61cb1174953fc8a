# mwd-web's page in headless Chromium (chromedriver, python3-selenium) and
# python3-websockets clients, against mwd-web, mwdd and mwd-sim started by
# each script; Debian's /usr/bin/python3 has those packages.
set(web_browser_args --mwd-web $<TARGET_FILE:mwd-web> --mwdd $<TARGET_FILE:mwdd> --mwd-sim $<TARGET_FILE:mwd-sim>)

# Checks 1-9 and 12: the page as a person uses it (one shared setup, the
# `well` scenario with short stations); screenshots kept as artefacts.
add_test(NAME web_browser.page
         COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser_page_test.py ${web_browser_args}
                 --mwdctl $<TARGET_FILE:mwdctl> --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
set_tests_properties(web_browser.page PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)

# Checks 10 and 11: 20 sessions at once (2 Chromium pages, 17 websockets
# clients, one raw client that stops reading), and hostile WebSocket input.
add_test(NAME web_browser.sessions_hostile
         COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sessions_hostile_test.py ${web_browser_args})
set_tests_properties(web_browser.sessions_hostile PROPERTIES LABELS integration TIMEOUT 240 SKIP_RETURN_CODE 77)

# The calibration's QC flags (expired, temperature out of range) on the page.
add_test(NAME web_browser.calibration_alarms
         COMMAND ${MWD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibration_alarm_test.py ${web_browser_args}
                 --mwdctl $<TARGET_FILE:mwdctl> --screenshots ${CMAKE_CURRENT_BINARY_DIR}/calibration-screenshots)
set_tests_properties(web_browser.calibration_alarms PROPERTIES LABELS integration TIMEOUT 180 SKIP_RETURN_CODE 77)
