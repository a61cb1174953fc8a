# Modbus-RTU figures: polls/s over a pty (the link and a bare libmodbus loop
# against mwd-sim) and the theoretical line maxima. Not a timed test.
add_executable(rtu_poll_rate rtu_poll_rate.cpp)
target_link_libraries(rtu_poll_rate PRIVATE mwd_rtu_link PkgConfig::libmodbus)
target_compile_definitions(rtu_poll_rate PRIVATE MWD_SIM_PATH="$<TARGET_FILE:mwd-sim>")
add_dependencies(rtu_poll_rate mwd-sim)
