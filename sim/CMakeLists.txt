# sim: the simulated downhole tool's physics (attitude, field, sensor errors,
# noise), shared by mwd-sim and by mwdd's simulated link.
add_library(mwd_sim STATIC tool_model.cpp)
mwd_export_headers(mwd_sim)
target_link_libraries(mwd_sim PUBLIC mwd::core)
