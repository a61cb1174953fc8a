# drivers: the tool links. Wire encoding and decoding live apart from the
# socket and serial code, so that the fuzzers and mwd-sim share them.
add_library(mwd_tool_link STATIC tool_link.cpp)
target_link_libraries(mwd_tool_link PUBLIC mwd::core)
mwd_export_headers(mwd_tool_link HEADERS clock.hpp)

add_subdirectory(can)
add_subdirectory(modbus)
add_subdirectory(sim)
add_subdirectory(replay)
