#include "drivers/replay/replay_link.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "drivers/clock.hpp"
#include "record/recording_header.hpp"

namespace mwd::drivers {

void ReplayLinkConfig::validate() const {
  if (files.empty()) throw std::invalid_argument("recordings: give at least one recording file or directory");
  if (!(speed >= 0.01 && speed <= 1000.0)) throw std::invalid_argument("speed: must be between 0.01 and 1000");
}

std::vector<std::string> expand_recordings(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::string> inside;
      for (const auto& e : std::filesystem::directory_iterator(p, ec))
        if (e.path().extension() == record::kFileSuffix) inside.push_back(e.path().string());
      if (inside.empty())
        throw std::invalid_argument(p + ": no " + std::string(record::kFileSuffix) + " files in this directory");
      std::sort(inside.begin(), inside.end());
      files.insert(files.end(), inside.begin(), inside.end());
    } else if (std::filesystem::exists(p, ec)) {
      files.push_back(p);
    } else {
      throw std::invalid_argument(p + ": no such recording");
    }
  }
  return files;
}

ReplayLink::ReplayLink(ReplayLinkConfig config) : config_(std::move(config)) { config_.validate(); }

std::string ReplayLink::describe() const {
  char speed[32];
  std::snprintf(speed, sizeof speed, "%g", config_.speed);
  return "replay of " + std::to_string(config_.files.size()) + " recording path(s) at " + speed + "x" +
         (config_.loop ? ", looped" : "");
}

bool ReplayLink::open(std::string& error) {
  try {
    files_ = expand_recordings(config_.files);
  } catch (const std::exception& e) {
    error = e.what();
    error_ = error;
    state_ = LinkState::down;
    return false;
  }
  file_ = 0;
  have_pending_ = have_origin_ = false;
  shift_ = 0;
  if (!open_file(0)) {
    error = error_;
    state_ = LinkState::down;
    return false;
  }
  state_ = LinkState::connecting;
  return true;
}

bool ReplayLink::open_file(std::size_t index) noexcept {
  try {
    std::string error;
    block_.clear();
    in_block_ = 0;
    if (!reader_.open(files_[index], error)) {
      error_ = error;
      ++counters_.bad_frames;
      return false;
    }
    file_ = index;
    record::RecordingHeader header;
    std::string header_error;
    run_ = record::header_from_json(reader_.header_json(), header, header_error) ? header.run : std::string();
    return true;
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
}

bool ReplayLink::next_frame() noexcept {
  try {
    while (true) {
      while (in_block_ < block_.size()) {
        const record::Record& r = block_[in_block_++];
        if (r.kind != record::RecordKind::frame) continue;
        pending_ = r.frame;
        return true;
      }
      block_.clear();
      in_block_ = 0;
      const auto step = reader_.next(block_);
      if (step == record::RecordingReader::Step::block) continue;
      if (step == record::RecordingReader::Step::damaged) {
        error_ = reader_.problem();
        ++counters_.bad_frames;
        continue;
      }
      if (!reader_.problem().empty()) error_ = reader_.problem();
      // The end of this file: the next one, or the first again with loop.
      std::size_t next = file_ + 1;
      if (next >= files_.size()) {
        if (!config_.loop) return false;
        next = 0;
        shift_ = shift_ + last_rec_mono_ - origin_rec_mono_ + 10'000'000;  // the loop continues 10 ms later
        seq_shift_ = last_seq_ + 1;
        ++counters_.reconnects;
      }
      const std::string run = run_;
      if (!open_file(next)) {
        if (next == 0) return false;
        file_ = next;  // skip an unreadable file
      } else if (run_ != run) {
        // Another run (mwdd restarted, with its own monotonic clock): it is
        // played straight after the previous one.
        have_origin_ = false;
        shift_ = 0;
        seq_shift_ = last_seq_ + 1;
      }
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
}

std::size_t ReplayLink::poll(std::span<RawFrame> out, int max_wait_ms) noexcept {
  if (state_ == LinkState::closed || state_ == LinkState::down) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::max(1, max_wait_ms)));
    return 0;
  }
  ++counters_.polls;
  const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
  const std::int64_t deadline = now + static_cast<std::int64_t>(max_wait_ms) * 1'000'000;
  std::size_t n = 0;
  while (n < out.size()) {
    if (!have_pending_) {
      if (!next_frame()) {
        state_ = LinkState::tool_offline;
        if (error_.empty())
          error_ = "end of recording";
        else if (error_.find("end of recording") == std::string::npos)
          error_ += "; end of recording";
        break;
      }
      have_pending_ = true;
    }
    if (!have_origin_) {
      origin_rec_mono_ = pending_.mono_ns;
      origin_now_mono_ = now;
      have_origin_ = true;
    }
    // When this frame is due: its recorded offset from the first, at speed.
    const std::int64_t rec_offset = pending_.mono_ns + shift_ - origin_rec_mono_;
    const std::int64_t due =
        origin_now_mono_ + static_cast<std::int64_t>(static_cast<double>(rec_offset) / config_.speed);
    const std::int64_t t = clock_ns(CLOCK_MONOTONIC);
    if (due > t) {
      if (n > 0 || due > deadline) {
        if (n == 0) std::this_thread::sleep_for(std::chrono::nanoseconds(deadline - t));
        break;
      }
      std::this_thread::sleep_for(std::chrono::nanoseconds(due - t));
    }
    RawFrame f = pending_;
    last_rec_mono_ = pending_.mono_ns;
    // The monotonic time is when the frame is played: the clock the display
    // clients' throttles, their connection times and the PLC's data age live in.
    f.mono_ns = std::max(clock_ns(CLOCK_MONOTONIC), due);
    f.seq = pending_.seq + seq_shift_;  // recorded gaps stay visible; a loop goes on counting
    last_seq_ = f.seq;
    out[n++] = f;
    ++counters_.frames;
    have_pending_ = false;
    state_ = LinkState::up;
  }
  if (n == 0 && state_ == LinkState::tool_offline) {
    const std::int64_t t = clock_ns(CLOCK_MONOTONIC);
    if (deadline > t) std::this_thread::sleep_for(std::chrono::nanoseconds(deadline - t));
  }
  return n;
}

void ReplayLink::close() noexcept {
  state_ = LinkState::closed;
  block_.clear();
}

}  // namespace mwd::drivers
