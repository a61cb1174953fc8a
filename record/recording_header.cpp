#include "record/recording_header.hpp"

#include <limits>

#include <nlohmann/json.hpp>

#include "record/recording_format.hpp"

namespace mwd::record {

std::string header_to_json(const RecordingHeader& h) {
  nlohmann::ordered_json j;
  j["format"] = "mwdd-recording";
  j["version"] = kFormatVersion;
  j["source"] = h.source;
  j["release"] = h.release;
  j["run"] = h.run;
  j["file_index"] = h.file_index;
  j["created_utc_ns"] = h.created_utc_ns;
  j["link"] = h.link;
  j["config_file"] = h.config_file;
  j["config"] = h.config_toml;
  j["calibration"] = h.calibration ? nlohmann::ordered_json(*h.calibration) : nlohmann::ordered_json();
  if (!h.note.empty()) j["note"] = h.note;
  nlohmann::ordered_json start;
  start["exact"] = h.start_exact;
  start["next_survey_id"] = h.next_survey_id;
  start["fit_state"] = h.fit_state.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(h.fit_state);
  j["start"] = std::move(start);
  // A path or text that is not UTF-8 is written with replacement characters, never thrown.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

namespace {
// A member that must be a whole number in [0, max] (a damaged or hostile
// header must not reach a float-to-integer conversion out of range).
template <typename T>
bool whole(const nlohmann::json& j, const char* key, T fallback, T& out, std::string& error) {
  const auto it = j.find(key);
  if (it == j.end()) {
    out = fallback;
    return true;
  }
  if (!it->is_number_unsigned() && !(it->is_number_integer() && it->template get<std::int64_t>() >= 0)) {
    error = std::string("header member ") + key + " is not a whole number of at least 0";
    return false;
  }
  const std::uint64_t v = it->template get<std::uint64_t>();
  if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
    error = std::string("header member ") + key + " is out of range";
    return false;
  }
  out = static_cast<T>(v);
  return true;
}
}  // namespace

bool header_from_json(std::string_view json, RecordingHeader& h, std::string& error) {
  const auto j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = "the header is not a JSON object";
    return false;
  }
  try {
    if (j.value("format", "") != "mwdd-recording") {
      error = "the header does not describe an mwdd recording";
      return false;
    }
    h.source = j.value("source", "mwdd");
    h.release = j.value("release", "");
    h.run = j.value("run", "");
    if (!whole(j, "file_index", std::uint32_t{0}, h.file_index, error)) return false;
    h.created_utc_ns = 0;
    if (const auto it = j.find("created_utc_ns"); it != j.end()) {
      // Any int64 (a time before 1970 included); nothing else.
      if (!it->is_number_integer() ||
          (it->is_number_unsigned() &&
           it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))) {
        error = "header member created_utc_ns is not a whole number of nanoseconds";
        return false;
      }
      h.created_utc_ns = it->get<std::int64_t>();
    }
    h.link = j.value("link", "");
    h.config_file = j.value("config_file", "");
    h.config_toml = j.at("config").get<std::string>();
    h.note = j.value("note", "");
    h.calibration.reset();
    if (const auto it = j.find("calibration"); it != j.end() && !it->is_null()) {
      if (!it->is_string()) {
        error = "header member calibration is neither the calibration file's text nor null";
        return false;
      }
      h.calibration = it->get<std::string>();
    }
    const auto& start = j.at("start");
    h.start_exact = start.value("exact", false);
    if (!whole(start, "next_survey_id", std::uint64_t{1}, h.next_survey_id, error)) return false;
    const auto& fit = start.at("fit_state");
    h.fit_state = fit.is_null() ? std::string() : fit.get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    error = std::string("the header lacks a member a replay needs: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace mwd::record
