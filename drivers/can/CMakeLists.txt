# The SocketCAN tool link. mwd_can_wire is pure code (configuration, codec,
# counter pairing, error-frame decoding) shared by the link, mwd-sim and the
# fuzzer; mwd_can_link holds the socket and the link itself.
add_library(mwd_can_wire STATIC
  can_config.cpp
  can_codec.cpp
  sample_pairer.cpp
  error_frame.cpp
)
target_link_libraries(mwd_can_wire PUBLIC mwd_tool_link)
mwd_export_headers(mwd_can_wire HEADERS can_frame.hpp)

add_library(mwd_can_link STATIC
  can_socket.cpp
  can_link.cpp
)
target_link_libraries(mwd_can_link PUBLIC mwd_can_wire)
mwd_export_headers(mwd_can_link)
