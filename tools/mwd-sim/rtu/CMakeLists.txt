# mwd-sim's Modbus-RTU runner: a libmodbus slave on a pty or serial device.
add_library(mwd_sim_rtu STATIC
  rtu_tool.cpp
  rtu_sim_options.cpp
  rtu_slave.cpp
  pty_port.cpp
  truth_log.cpp
)
target_link_libraries(mwd_sim_rtu PUBLIC mwd_sim_options PRIVATE mwd_rtu_wire mwd_cli_args PkgConfig::libmodbus)
mwd_export_headers(mwd_sim_rtu)
