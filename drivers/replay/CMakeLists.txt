# The replay link: a recording played into a running mwdd.
add_library(mwd_replay_link STATIC replay_link.cpp)
mwd_export_headers(mwd_replay_link)
target_link_libraries(mwd_replay_link PUBLIC mwd_tool_link mwd_record)
