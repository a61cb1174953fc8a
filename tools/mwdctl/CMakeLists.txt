# mwdctl: offline commands (and, with the daemon, the display client).

# The wellpath options of a survey listing (mwdctl surveys), over the [wellpath] table.
add_library(mwd_wellpath_options STATIC wellpath_options.cpp)
mwd_export_headers(mwd_wellpath_options)
target_link_libraries(mwd_wellpath_options PUBLIC mwd_wellpath_config mwd_cli_args)

# mwdctl's CSV reader, and the paper's Table 1 read with it (the tests' and
# the vector figures' too): small, so a benchmark can link it without mwdd.
add_library(mwd_csv_table STATIC csv_table.cpp paper_table1.cpp)
mwd_export_headers(mwd_csv_table)
target_link_libraries(mwd_csv_table PUBLIC mwd::core mwd_daemon_base)

add_library(mwdctl_lib STATIC fit_command.cpp display_client.cpp watch_command.cpp field_command.cpp vector_command.cpp
  surveys_command.cpp survey_request_command.cpp stand_capture_command.cpp replay_command.cpp record_import_command.cpp
  calibrate_tool_command.cpp)
mwd_export_headers(mwdctl_lib)
target_link_libraries(mwdctl_lib PUBLIC mwd_wellpath_options mwd_csv_table mwd_calibration_file)
target_link_libraries(mwdctl_lib PUBLIC mwd::core nlohmann_json::nlohmann_json)
target_link_libraries(mwdctl_lib PUBLIC mwd_geo mwd_wmm_embedded)
target_link_libraries(mwdctl_lib PUBLIC mwd_survey_log)
# replay runs mwdd's own configuration loader and frame processing
target_link_libraries(mwdctl_lib PUBLIC mwdd_lib mwd_record)
# record-import decodes candump logs with the CAN link's own codec and pairing
target_link_libraries(mwdctl_lib PUBLIC mwd_can_wire)

# uplink-watch: mwd-uplink's topics on an MQTT broker, with Debian's libmosquitto.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET libmosquitto)
add_library(mwdctl_uplink_watch STATIC uplink_watch_command.cpp)
mwd_export_headers(mwdctl_uplink_watch)
target_link_libraries(mwdctl_uplink_watch PUBLIC mwd_cli_args mwd::text nlohmann_json::nlohmann_json PkgConfig::libmosquitto)

add_executable(mwdctl main.cpp)
target_link_libraries(mwdctl PRIVATE mwdctl_lib mwdctl_uplink_watch)
target_compile_definitions(mwdctl PRIVATE MWD_RELEASE="${PROJECT_VERSION}")  # the same release as mwdd's
install(TARGETS mwdctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
