# The PLC register server (Modbus TCP and a Modbus-RTU slave): docs/plc-registers.md.
# It runs on mwdd_lib's EventLoop and reads its configuration with
# ConfigReader, so it links mwdd_lib (a cycle of static libraries when
# mwdd_lib links it back, which CMake resolves).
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
target_include_directories(mwdd_plc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mwdd_plc PUBLIC mwdd_lib PkgConfig::libmodbus PkgConfig::libsystemd)

# For the fuzzer, which compiles the framing sources itself so that they are
# instrumented for coverage (tests/plc/CMakeLists.txt).
add_library(mwdd_plc_headers INTERFACE)
target_include_directories(mwdd_plc_headers INTERFACE ${PROJECT_SOURCE_DIR})
set(MWD_PLC_FRAMING_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/mbap_framer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/rtu_framer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/modbus_request.cpp ${CMAKE_CURRENT_SOURCE_DIR}/register_map.cpp
    ${PROJECT_SOURCE_DIR}/core/crc16.cpp
    CACHE INTERNAL "PLC frame buffering and request checks")
