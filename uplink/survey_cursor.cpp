#include "uplink/survey_cursor.hpp"

#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "daemon/base/atomic_file.hpp"
#include "daemon/base/small_file.hpp"
#include "survey_log/checked_line.hpp"
#include "survey_log/log_id.hpp"
#include "text/errno_text.hpp"

namespace mwd::uplink {

namespace {
using daemon::SmallFile;
using daemon::SmallFileOptions;
using daemon::SmallFileStatus;

constexpr std::size_t kMaxCursorBytes = 4096;  // a cursor is one line of about 120 bytes
}  // namespace

std::string format_cursor(const SurveyCursor& c) {
  std::string out = "{\"format\":\"mwd-uplink-cursor\",\"version\":1,\"log_id\":\"" + c.log_id +
                    "\",\"acked_id\":" + std::to_string(c.acked_id) + ",";
  survey_log::append_crc_member(out, 0);
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

bool parse_cursor(const std::string& line, SurveyCursor& c, std::string& why) {
  why = survey_log::check_crc_member(line, "cursor");
  if (!why.empty()) return false;
  const auto j = nlohmann::json::parse(line, nullptr, false);
  if (!j.is_object() || j.value("format", "") != "mwd-uplink-cursor" || !j.contains("version") ||
      !j["version"].is_number_integer() || j["version"].get<int>() != 1) {
    why = "not an mwd-uplink cursor of version 1";
    return false;
  }
  if (!j.contains("log_id") || !j["log_id"].is_string() || !j.contains("acked_id") ||
      !j["acked_id"].is_number_unsigned()) {
    why = "log_id or acked_id missing";
    return false;
  }
  SurveyCursor out;
  out.log_id = j["log_id"].get<std::string>();
  out.acked_id = j["acked_id"].get<std::uint64_t>();
  if (!out.log_id.empty() && !survey_log::is_log_id(out.log_id)) {
    why = "log_id is not a survey log id";
    return false;
  }
  c = out;
  return true;
}

CursorFile::CursorFile(std::string state_directory) : dir_(std::move(state_directory)), path_(dir_ + "/cursor.json") {}

SurveyCursor CursorFile::load(std::string& error) {
  error.clear();
  SmallFileOptions small;
  small.max_bytes = kMaxCursorBytes;
  SmallFile file = daemon::read_small_file(path_, small);
  switch (file.status) {
    case SmallFileStatus::ok:
    case SmallFileStatus::too_long:  // not a cursor: moved aside below
      break;
    case SmallFileStatus::missing: return {};
    case SmallFileStatus::cannot_open:
    case SmallFileStatus::cannot_read:
      error = path_ + ": " + text::errno_text(file.error_number) + " (publishing from the log's first survey)";
      return {};
    case SmallFileStatus::not_regular:
    case SmallFileStatus::no_memory: error = file.error + " (publishing from the log's first survey)"; return {};
  }
  std::string& text = file.bytes;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  SurveyCursor c;
  std::string why;
  if (file.status == SmallFileStatus::too_long)
    why = "longer than " + std::to_string(kMaxCursorBytes) + " bytes";
  else if (parse_cursor(text, c, why))
    return c;
  const std::string aside = path_ + ".damaged-" + std::to_string(static_cast<long long>(std::time(nullptr)));
  const bool moved = ::rename(path_.c_str(), aside.c_str()) == 0;
  error = path_ + ": " + why + (moved ? "; moved aside to " + aside : "") +
          " (publishing from the log's first survey: the centre removes the duplicates)";
  return {};
}

bool CursorFile::save(const SurveyCursor& c, std::string& error) {
  return daemon::write_file_atomically(path_, format_cursor(c) + "\n", error);
}

}  // namespace mwd::uplink
