add_library(mwd_sim_link STATIC simulated_link.cpp)
# The simulated tool inside mwdd ([link] type = "sim"): the physics of sim/.
target_link_libraries(mwd_sim_link PUBLIC mwd_tool_link mwd_sim)
mwd_export_headers(mwd_sim_link)
