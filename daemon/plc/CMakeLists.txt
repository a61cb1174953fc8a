# The PLC register server (Modbus TCP and a Modbus-RTU slave): docs/plc-registers.md.
# It runs on the base's EventLoop, serves its Snapshot and reads its
# configuration with its ConfigReader; mwdd_lib links it.
add_library(mwdd_plc STATIC
  plc_config.cpp
  register_map.cpp
  modbus_request.cpp
  mbap_framer.cpp
  rtu_framer.cpp
  listen_socket.cpp
  peer_policy.cpp
  plc_tcp_server.cpp
  plc_rtu_slave.cpp
  plc_server.cpp
)
mwd_export_headers(mwdd_plc HEADERS image_source.hpp plc_counters.hpp plc_sources.hpp)
target_link_libraries(mwdd_plc PUBLIC mwd_daemon_base mwd::core PkgConfig::libmodbus PkgConfig::libsystemd)

# For the fuzzer, which compiles the framing sources itself so that they are
# instrumented for coverage (tests/daemon/plc/CMakeLists.txt).
add_library(mwdd_plc_headers INTERFACE)
target_include_directories(mwdd_plc_headers INTERFACE ${PROJECT_BINARY_DIR}/exported/mwdd_plc
                           ${PROJECT_BINARY_DIR}/exported/mwd_daemon_base ${PROJECT_BINARY_DIR}/exported/mwd_core)
target_link_libraries(mwdd_plc_headers INTERFACE Eigen3::Eigen)
set(MWD_PLC_FRAMING_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/mbap_framer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/rtu_framer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/modbus_request.cpp ${CMAKE_CURRENT_SOURCE_DIR}/register_map.cpp
    ${PROJECT_SOURCE_DIR}/core/crc16.cpp
    CACHE INTERNAL "PLC frame buffering and request checks")
