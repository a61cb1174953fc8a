#include "uplink/topics.hpp"

namespace mwd::uplink {

Topics::Topics(const std::string& rig, const std::string& well) {
  const std::string base = std::string(kTopicRoot) + "/" + rig + "/" + well + "/";
  survey = base + "survey";
  survey_latest = base + "survey/latest";
  fit = base + "fit";
  vector = base + "vector";
  qc = base + "qc";
  link = base + "link";
  live = base + "live/latest";
  online = base + "online";
}

Payloads::Payloads(const std::string& rig, const std::string& well) : rig_(rig), well_(well) {
  text::JsonWriter w(head_);
  w.begin().field("rig", rig_).field("well", well_).finish();
  head_ += ',';  // a line's members follow
}

std::string Payloads::survey(std::string_view log_id, std::string_view record) const {
  std::string out;
  out.reserve(head_.size() + log_id.size() + record.size() + 24);
  text::JsonWriter w(out);
  w.begin().field("rig", rig_).field("well", well_).field("log_id", log_id).raw_field("survey", record).end();
  w.finish();
  return out;
}

std::string Payloads::line(std::string_view display_line) const {
  if (display_line.size() < 2 || display_line.front() != '{') return std::string(display_line);
  std::string out(head_);
  out.append(display_line.substr(1));
  return out;
}

std::string_view survey_record_of(std::string_view line) {
  constexpr std::string_view prefix = "{\"class\":\"SURVEY_RECORD\",\"survey\":{";
  // The line ends with the record's '}' and then the line's own.
  if (line.size() < prefix.size() + 2 || line.substr(0, prefix.size()) != prefix ||
      line.substr(line.size() - 2) != "}}")
    return {};
  return line.substr(prefix.size() - 1, line.size() - prefix.size());
}

}  // namespace mwd::uplink
