// A ToolLink that plays a recording (record/) into a running mwdd, in the
// recording's own time or N times faster, so the display socket, the PLC
// registers and every client run against a field recording. The frames keep
// their recorded counts, seq and UTC time; their monotonic time is when they
// are played, the clock the display clients and the PLC's data age live in.
// At speed 1 processing so sees the live intervals; at speed N, N times
// shorter ones (time-based settings such as [station_survey] still_time_s act
// on the played time: `mwdctl replay` is the exact replay at any speed).
// Several runs in the list are played one after the other. Recorded display
// commands are not applied: the replaying daemon's own clients give theirs.
// At the end the link reports tool_offline ("end of recording"), or starts
// again with loop.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/tool_link.hpp"
#include "record/recording_file.hpp"

namespace mwd::drivers {

struct ReplayLinkConfig {
  std::vector<std::string> files;  // recordings in time order (a directory: its .mwdrec files)
  double speed = 1.0;              // 1: real time
  bool loop = false;
  void validate() const;  // throws std::invalid_argument naming the setting
};

// The files a list of recordings and directories stands for, sorted within
// each directory. Throws std::invalid_argument for a missing path or an empty directory.
std::vector<std::string> expand_recordings(const std::vector<std::string>& paths);

class ReplayLink final : public ToolLink {
 public:
  explicit ReplayLink(ReplayLinkConfig config);

  bool open(std::string& error) override;
  std::size_t poll(std::span<RawFrame> out, int max_wait_ms) noexcept override;
  void close() noexcept override;
  LinkState state() const noexcept override { return state_; }
  LinkCounters counters() const noexcept override { return counters_; }
  std::string describe() const override;
  std::string last_error() const override { return error_; }

 private:
  bool next_frame() noexcept;  // loads pending_; false at the end of the last file
  bool open_file(std::size_t index) noexcept;

  ReplayLinkConfig config_;
  std::vector<std::string> files_;
  std::size_t file_ = 0;
  record::RecordingReader reader_;
  std::vector<record::Record> block_;
  std::size_t in_block_ = 0;
  RawFrame pending_{};
  bool have_pending_ = false;
  bool have_origin_ = false;
  std::int64_t origin_rec_mono_ = 0;  // the first frame's recorded monotonic time
  std::int64_t origin_now_mono_ = 0;  // when it was played
  std::int64_t shift_ = 0;            // added to recorded times after a loop
  std::int64_t last_rec_mono_ = 0;
  std::uint64_t seq_shift_ = 0, last_seq_ = 0;
  std::string run_;  // the run of the file being played
  LinkState state_ = LinkState::closed;
  LinkCounters counters_{};
  std::string error_;
};

}  // namespace mwd::drivers
