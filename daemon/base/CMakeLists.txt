# The daemon's base: what mwdd, its PLC and WITS servers and its client
# programs (mwd-web, mwd-uplink, mwdctl) share. The validated configuration
# reader, the journal log, the I/O event loop and the snapshot it serves,
# outbound buffering of socket clients, and careful file handling.
add_library(mwd_daemon_base STATIC config_reader.cpp log.cpp private_file.cpp atomic_file.cpp host_address.cpp
            log_level_config.cpp event_loop.cpp outbound_buffer.cpp small_file.cpp)
mwd_export_headers(mwd_daemon_base HEADERS send_pending.hpp snapshot.hpp)
target_link_libraries(mwd_daemon_base PUBLIC mwd::text tomlplusplus::tomlplusplus)

# The [wellpath] table of a survey listing (mwd-web's configuration, mwdctl's --wellpath FILE).
add_library(mwd_wellpath_config STATIC wellpath_config.cpp)
mwd_export_headers(mwd_wellpath_config)
target_link_libraries(mwd_wellpath_config PUBLIC mwd_daemon_base mwd_survey_log)

# The calibration file of a tool's sensors (mwdd's [calibration] file, mwdctl calibrate-tool).
add_library(mwd_calibration_file STATIC calibration_file.cpp)
mwd_export_headers(mwd_calibration_file)
target_link_libraries(mwd_calibration_file PUBLIC mwd_daemon_base mwd::core)
