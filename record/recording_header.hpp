// The JSON header of a recording file: which run it belongs to, the
// configuration in force (every setting, resolved) and the state the file
// starts from. docs/recording.md lists the members.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mwd::record {

struct RecordingHeader {
  std::string source = "mwdd";  // "mwdd", or "import" for mwdctl record-import
  std::string release;
  std::string run;               // the run's id: the files of one run share it
  std::uint32_t file_index = 0;  // 0: the run's first file
  std::int64_t created_utc_ns = 0;
  std::string link;         // the link's description
  std::string config_file;  // where the configuration came from
  std::string config_toml;  // the resolved configuration
  std::string note;         // import: what it was made from
  // The text of the calibration file in force ([calibration] file), so that a
  // replay calibrates as the run did; none: the inline keys of config_toml.
  std::optional<std::string> calibration;
  // The state the file starts from. exact: the run's start-up state (the
  // first file of a run); otherwise the last fit installed before the file.
  bool start_exact = true;
  std::uint64_t next_survey_id = 1;
  std::string fit_state;  // serialize_fit_state text, or empty: no fit
};

std::string header_to_json(const RecordingHeader& h);
// False with the reason for a header without the members a replay needs.
bool header_from_json(std::string_view json, RecordingHeader& h, std::string& error);

}  // namespace mwd::record
