# daemon: mwdd itself. main.cpp stays thin; the rest is a library the tests link.
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

# The pieces mwdd shares with its client programs (mwd-web): the validated
# configuration reader and the journal log.
add_library(mwd_daemon_base STATIC config_reader.cpp log.cpp private_file.cpp atomic_file.cpp host_address.cpp log_level_config.cpp)
target_include_directories(mwd_daemon_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mwd_daemon_base PUBLIC tomlplusplus::tomlplusplus)

add_library(mwdd_lib STATIC
  json_writer.cpp
  display_protocol.cpp
  display_command.cpp
  fit_state.cpp
  state_store.cpp
  state_directory.cpp
  survey_store.cpp
  pipeline.cpp
  event_loop.cpp
  display_server.cpp
  daemon_config.cpp
  field_config.cpp
  station_survey_output.cpp
  daemon.cpp
  frame_stage.cpp
  replay_runner.cpp
  config_diff.cpp
  record_config.cpp
  recorder.cpp
  wits/wits_record.cpp
  wits/wits_output.cpp
)
target_include_directories(mwdd_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mwdd_lib PUBLIC MWD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(mwdd_lib PUBLIC mwd_daemon_base mwd::core mwd_tool_link mwd_sim_link mwd_can_link mwd_rtu_link
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus PkgConfig::libsystemd Threads::Threads
                      mwd_geo mwd_wmm_embedded mwd_survey_log mwd_record mwd_replay_link)

add_executable(mwdd main.cpp)
target_link_libraries(mwdd PRIVATE mwdd_lib)
install(TARGETS mwdd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
add_subdirectory(plc)
# mwdd_plc uses the loop, log and config reader of mwdd_lib, and mwdd_lib uses it: two static libraries in a cycle.
target_link_libraries(mwdd_lib PUBLIC mwdd_plc)
