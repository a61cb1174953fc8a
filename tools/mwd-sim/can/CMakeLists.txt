add_library(mwd_sim_can STATIC can_tool.cpp can_tool_options.cpp)
target_link_libraries(mwd_sim_can PUBLIC mwd_sim_model mwd_can_link)
