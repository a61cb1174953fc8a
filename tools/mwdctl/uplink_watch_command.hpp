// `mwdctl uplink-watch`: the operations centre's view of every rig that
// mwd-uplink publishes to an MQTT broker (mwd/v1/<rig>/<well>/...), one row
// per rig and well. The folding of messages into rows and the formatting of
// the rows are pure (tests/tools/mwdctl/uplink_watch_test.cpp); uplink_watch_main
// adds the MQTT client (libmosquitto) and the terminal.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace mwd::tools {

int uplink_watch_main(int argc, char** argv, std::ostream& out, std::ostream& err);

namespace uplink_watch {

// Times are UTC seconds since the epoch; NaN where not known.
struct SurveyInfo {
  std::string log_id;
  std::uint64_t id = 0;
  std::optional<double> md_m, inclination_deg, azimuth_true_deg;
  std::optional<bool> qc_pass;
  std::string utc;  // when the survey was taken (the record's "utc")
  double at = 0.0;  // that time, or when the message came if "utc" is not a time
};

struct LinkInfo {
  std::string mwdd;  // "connected" / "disconnected"
  std::string tool;  // mwdd's tool link state; empty for null
  std::string log_id;
  std::optional<std::uint64_t> acked_id, backlog;
  double at = 0.0;
};

struct QcInfo {
  bool live_known = false;                           // "live" was an object (null: no valid frame yet)
  std::optional<bool> live_pass;                     // null in the payload: not decided
  bool gravity = false, field = false, dip = false;  // true: that live check FAILED
  std::optional<std::uint64_t> station_id;
  std::optional<bool> station_pass;
  double at = 0.0;
};

struct FitInfo {
  bool accepted = false;
  std::optional<std::uint64_t> fit_id;  // the accepted fit's id (a refused FIT has none)
  std::string reason;                   // why a refit was refused
  double at = 0.0;
};

struct VectorInfo {
  std::string event;
  bool accepted = false;
  std::optional<std::uint64_t> in_force_id;
  double at = 0.0;
};

struct RigRow {
  std::string rig, well;
  std::optional<bool> online;
  double online_at = 0.0;  // when the change was seen; NaN for a retained value (its age is not known)
  std::optional<LinkInfo> link;
  std::optional<SurveyInfo> survey;
  std::optional<QcInfo> qc;
  std::optional<FitInfo> fit;
  std::optional<VectorInfo> vector;
  // From live/latest: the fit the live frames are corrected with (null: none).
  bool live_seen = false;
  std::optional<std::uint64_t> live_fit_id;
  double live_at = 0.0;
  std::uint64_t messages = 0, malformed = 0;

  // The fit in force: the accepted FIT's id, else what the live frames use.
  std::optional<std::uint64_t> fit_in_force() const;
};

enum class FoldResult { folded, ignored, malformed };

class Table {
 public:
  // One MQTT message. `retained`: the broker's retain flag on delivery (a
  // value stored before we subscribed). `received` is the UTC time now.
  // Never throws: a payload that is not what the topic carries is counted.
  FoldResult fold(std::string_view topic, std::string_view payload, bool retained, double received);

  const std::map<std::pair<std::string, std::string>, RigRow>& rows() const { return rows_; }
  std::uint64_t messages() const { return messages_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t ignored() const { return ignored_; }
  const std::string& last_malformed() const { return last_malformed_; }  // topic and why

 private:
  FoldResult fold_unchecked(std::string_view topic, std::string_view payload, bool retained, double received,
                            std::string& why);
  std::map<std::pair<std::string, std::string>, RigRow> rows_;
  std::uint64_t messages_ = 0, malformed_ = 0, ignored_ = 0;
  std::string last_malformed_;
};

// 2026-07-02T14:03:21.123Z (any number of fraction digits; Z or +00:00).
std::optional<double> parse_utc(std::string_view text);

// "5s", "12m", "3h", "2d"; "-" for NaN. Negative ages (a rig clock ahead
// of ours) count as 0.
std::string age_text(double age_s);

// A rig/well name as mwd-uplink allows it: 1 to 64 of [A-Za-z0-9._-].
bool is_name(std::string_view s);

// The table: a header line, then one line per rig and well, at most 117 columns.
std::vector<std::string> table_lines(const Table& t, double now);
std::string row_line(const RigRow& r, double now);

// One object per rig and well for --json ("rig" and "well" first).
nlohmann::ordered_json row_json(const RigRow& r, double now);

struct BrokerAddress {
  std::string host;
  int port = 0;
};
// HOST[:PORT] or [V6ADDR][:PORT]; the default port is 1883, 8883 with TLS.
// Throws UsageError.
BrokerAddress parse_broker(std::string_view text, bool tls);

}  // namespace uplink_watch
}  // namespace mwd::tools
