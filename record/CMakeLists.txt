# record: the recording format (frames, commands and link events of a run),
# its writer and its reader. Used by mwdd's recorder, mwdctl replay and
# record-import, and the replay link.
find_package(PkgConfig REQUIRED)
pkg_check_modules(libzstd REQUIRED IMPORTED_TARGET libzstd)
add_library(mwd_record STATIC block_codec.cpp recording_file.cpp recording_header.cpp)
mwd_export_headers(mwd_record HEADERS little_endian.hpp recording_format.hpp)
target_link_libraries(mwd_record PUBLIC mwd_tool_link mwd::core PRIVATE PkgConfig::libzstd nlohmann_json::nlohmann_json)
