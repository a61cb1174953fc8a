# mwd-uplink: surveys, fits, QC and live values to an MQTT broker, with
# store-and-forward (docs/uplink.md). A client of mwdd's display socket;
# Debian's libmosquitto (MQTT 5) with OpenSSL for TLS.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET libmosquitto)
find_package(OpenSSL REQUIRED)
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)

# What the tests link: everything but main().
add_library(mwd_uplink_lib STATIC uplink_config.cpp ack_window.cpp survey_cursor.cpp topics.cpp display_link.cpp
            mqtt_link.cpp uplink_service.cpp worker_supervisor.cpp)
mwd_export_headers(mwd_uplink_lib)
target_compile_definitions(mwd_uplink_lib PUBLIC MWD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(mwd_uplink_lib PUBLIC mwd_daemon_base mwd_tool_link mwd_survey_log nlohmann_json::nlohmann_json
                      PkgConfig::libmosquitto OpenSSL::SSL OpenSSL::Crypto PkgConfig::libsystemd)

add_executable(mwd-uplink main.cpp)
target_link_libraries(mwd-uplink PRIVATE mwd_uplink_lib)
install(TARGETS mwd-uplink RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
