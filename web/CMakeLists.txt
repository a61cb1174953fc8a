# mwd-web: the rig-floor display (docs/mwd-web.md). A client of mwdd's display
# socket; Boost.Beast for HTTP and the WebSocket, OpenSSL for HTTPS.
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)

file(GLOB MWD_WEB_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
list(SORT MWD_WEB_ASSETS)
set(MWD_WEB_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
string(REPLACE ";" "|" _mwd_web_asset_arg "${MWD_WEB_ASSETS}")  # one command argument
add_custom_command(
  OUTPUT ${MWD_WEB_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${_mwd_web_asset_arg}" -DOUTPUT=${MWD_WEB_ASSETS_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${MWD_WEB_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the page's assets" VERBATIM)

# What the tests link: everything but the server's sockets.
add_library(mwd_web_lib STATIC web_config.cpp request_origin.cpp page_command.cpp utf8_text.cpp survey_table.cpp
            upstream_link.cpp display_hub.cpp http_routes.cpp ${MWD_WEB_ASSETS_CPP})
mwd_export_headers(mwd_web_lib HEADERS browser_session.hpp browser_sink.hpp connection_slot.hpp embedded_assets.hpp http_session.hpp)
target_compile_definitions(mwd_web_lib PUBLIC MWD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(mwd_web_lib PUBLIC mwd_daemon_base mwd_wellpath_config mwd_survey_log mwd::core
                      nlohmann_json::nlohmann_json Boost::headers)

add_executable(mwd-web main.cpp web_server.cpp)
target_link_libraries(mwd-web PRIVATE mwd_web_lib OpenSSL::SSL OpenSSL::Crypto PkgConfig::libsystemd)
mwd_export_headers(mwd-web)
install(TARGETS mwd-web RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
