# mwd-sim: the simulated downhole tool on a real link (CAN or Modbus-RTU); its
# physics is the sim/ library.

# The runners' shared options (sim_options.hpp) and the stand mode.
add_library(mwd_sim_options STATIC stand_pose.cpp)
mwd_export_headers(mwd_sim_options HEADERS sim_options.hpp)
target_link_libraries(mwd_sim_options PUBLIC mwd_sim)

# Each link's runner (run_can_tool, run_rtu_tool in sim_options.hpp) is a library of its own.
add_subdirectory(can)   # mwd_sim_can
add_subdirectory(rtu)   # mwd_sim_rtu

add_executable(mwd-sim main.cpp)
target_link_libraries(mwd-sim PRIVATE mwd_sim_options mwd_sim_can mwd_sim_rtu mwd_cli_args)
install(TARGETS mwd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
