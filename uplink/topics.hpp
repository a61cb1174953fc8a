// The topics and payloads mwd-uplink publishes (docs/uplink.md). Pure text
// building: no I/O. Names are checked (uplink_config.hpp) before they get here.
#pragma once

#include <string>
#include <string_view>

#include "text/json_writer.hpp"

namespace mwd::uplink {

inline constexpr const char* kTopicRoot = "mwd/v1";

struct Topics {
  Topics(const std::string& rig, const std::string& well);
  std::string survey;         // every survey of the log, QoS 1
  std::string survey_latest;  // the latest acknowledged survey, QoS 1, retained
  std::string fit;            // the latest FIT line, QoS 1, retained
  std::string vector;         // the latest VECTOR line, QoS 1, retained
  std::string qc;             // QC state, QoS 1, retained
  std::string link;           // mwdd's and the tool link's state, the backlog; QoS 1, retained
  std::string live;           // the latest SURVEY line, decimated; QoS 0, retained
  std::string online;         // true / false (the last will); QoS 1, retained
};

class Payloads {
 public:
  Payloads(const std::string& rig, const std::string& well);
  // {"rig":..,"well":..,"log_id":..,"survey":RECORD}: the record's bytes
  // unchanged, so that its crc32 member still checks.
  std::string survey(std::string_view log_id, std::string_view record) const;
  // A display-protocol line ({"class":...}) with "rig" and "well" put first.
  std::string line(std::string_view display_line) const;
  // {"rig":..,"well":.., then what members(w) writes (from "class" on)}.
  template <typename Members>
  std::string object(Members&& members) const {
    std::string out;
    text::JsonWriter w(out);
    w.begin().field("rig", rig_).field("well", well_);
    members(w);
    w.end().finish();
    return out;
  }

 private:
  std::string rig_;
  std::string well_;
  std::string head_;  // {"rig":"R","well":"W",
};

// The record of a SURVEY_RECORD line, or "" when the line is not one.
std::string_view survey_record_of(std::string_view line);

}  // namespace mwd::uplink
