# survey_log: the durable, append-only log of station surveys (surveys.jsonl
# in the state directory), its header and log id, its reader, the record format shared with mwdctl,
# and the survey listing (wellpath and CSV) shared by mwdctl and mwd-web.
add_library(mwd_survey_log STATIC
  checked_line.cpp
  log_id.cpp
  survey_log_header.cpp
  survey_record.cpp
  survey_log_reader.cpp
  survey_log.cpp
  survey_listing.cpp
)
add_library(mwd::survey_log ALIAS mwd_survey_log)
mwd_export_headers(mwd_survey_log)
target_link_libraries(mwd_survey_log PUBLIC mwd::core mwd::text PRIVATE nlohmann_json::nlohmann_json)
