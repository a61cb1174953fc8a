# Modbus-RTU tool link. mwd_rtu_wire is pure (register map, CRC, line timing,
# settings) and shared with mwd-sim and the tests; mwd_rtu_link is the
# libmodbus master behind the ToolLink interface.
add_library(mwd_rtu_wire STATIC rtu_register_map.cpp rtu_timing.cpp rtu_link_config.cpp)
mwd_export_headers(mwd_rtu_wire)
target_link_libraries(mwd_rtu_wire PUBLIC mwd_tool_link mwd::core)

add_library(mwd_rtu_link STATIC rtu_link.cpp rtu_error_class.cpp)
target_link_libraries(mwd_rtu_link PUBLIC mwd_rtu_wire PRIVATE PkgConfig::libmodbus)
mwd_export_headers(mwd_rtu_link)
