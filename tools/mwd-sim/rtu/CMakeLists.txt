add_library(mwd_sim_rtu STATIC rtu_tool.cpp)
target_link_libraries(mwd_sim_rtu PUBLIC mwd_sim_model)
