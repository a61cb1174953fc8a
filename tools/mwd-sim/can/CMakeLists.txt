add_library(mwd_sim_can STATIC can_tool.cpp)
target_link_libraries(mwd_sim_can PUBLIC mwd_sim_model)
