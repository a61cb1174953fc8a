# mwd-sim: the simulated downhole tool.
add_library(mwd_sim_model STATIC tool_model.cpp)
target_include_directories(mwd_sim_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mwd_sim_model PUBLIC mwd::core)

# Each link's runner (run_can_tool, run_rtu_tool in sim_options.hpp) is a library of its own.
add_subdirectory(can)   # mwd_sim_can
add_subdirectory(rtu)   # mwd_sim_rtu

add_executable(mwd-sim main.cpp)
target_link_libraries(mwd-sim PRIVATE mwd_sim_model mwd_sim_can mwd_sim_rtu)
install(TARGETS mwd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
