# daemon: mwdd itself. main.cpp stays thin; the rest is a library the tests link.
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(base)   # mwd_daemon_base, mwd_wellpath_config
add_subdirectory(plc)    # mwdd_plc, on the base
add_subdirectory(wits)   # mwdd_wits, on the base

# The pipeline's threads and what they hand on (the frame stage, the display
# lines, the recorder, the fit): a library of its own, so that the
# ThreadSanitizer build of its tests compiles only this and what it stands on.
add_library(mwdd_pipeline STATIC
  pipeline.cpp
  frame_stage.cpp
  display_protocol.cpp
  fit_state.cpp
  record_config.cpp
  recorder.cpp
  raw_average.cpp
)
mwd_export_headers(mwdd_pipeline HEADERS recorder_status.hpp spsc_ring.hpp)
target_link_libraries(mwdd_pipeline PUBLIC mwd_daemon_base mwd::core mwd_tool_link mwd_record mwd_text
                      nlohmann_json::nlohmann_json Threads::Threads)

add_library(mwdd_lib STATIC
  display_command.cpp
  state_store.cpp
  state_directory.cpp
  survey_store.cpp
  display_server.cpp
  daemon_config.cpp
  field_config.cpp
  station_survey_output.cpp
  daemon.cpp
  replay_runner.cpp
  config_diff.cpp
)
mwd_export_headers(mwdd_lib)
target_compile_definitions(mwdd_lib PUBLIC MWD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(mwdd_lib PUBLIC mwdd_pipeline mwd_daemon_base mwd_calibration_file mwdd_plc mwdd_wits mwd::core mwd_tool_link mwd_sim_link mwd_can_link mwd_rtu_link
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus PkgConfig::libsystemd Threads::Threads
                      mwd_geo mwd_wmm_embedded mwd_survey_log mwd_record mwd_replay_link mwd_text)

add_executable(mwdd main.cpp)
target_link_libraries(mwdd PRIVATE mwdd_lib)
install(TARGETS mwdd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
