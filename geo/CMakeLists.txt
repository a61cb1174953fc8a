# geo: the site's reference field beside core — the WMM2025 coefficients
# embedded at build time, and grid convergence through GeographicLib (which
# core must not depend on).

# Embed data/wmm/WMM2025.COF as a string, so nothing reads a data file at run time.
set(MWD_WMM_COF ${PROJECT_SOURCE_DIR}/data/wmm/WMM2025.COF)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MWD_WMM_COF})
file(READ ${MWD_WMM_COF} MWD_WMM_COF_TEXT)
configure_file(wmm2025_embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/wmm2025_embedded.cpp @ONLY)
add_library(mwd_wmm_embedded STATIC ${CMAKE_CURRENT_BINARY_DIR}/wmm2025_embedded.cpp)
mwd_export_headers(mwd_wmm_embedded HEADERS wmm2025_embedded.hpp)

# Debian 12's libgeographiclib-dev ships a pkg-config file, not a CMake package config.
pkg_check_modules(geographiclib REQUIRED IMPORTED_TARGET geographiclib)
add_library(mwd_geo STATIC grid_convergence.cpp site_input.cpp)
mwd_export_headers(mwd_geo)
target_link_libraries(mwd_geo PRIVATE PkgConfig::geographiclib)
