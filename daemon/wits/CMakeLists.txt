# The WITS level-0 output to the rig's EDR: records from the snapshot, on the I/O loop.
add_library(mwdd_wits STATIC wits_record.cpp wits_output.cpp)
mwd_export_headers(mwdd_wits)
target_link_libraries(mwdd_wits PUBLIC mwd_daemon_base)
