#include "daemon/raw_average.hpp"

#include <cmath>

#include "text/json_writer.hpp"
#include "text/utc_time.hpp"

namespace mwd::daemon {

void RawAverager::start(double seconds, std::uint64_t request_id) noexcept {
  *this = RawAverager{};
  active_ = true;
  seconds_ = seconds;
  request_id_ = request_id;
}

bool RawAverager::add(const drivers::RawFrame& f, bool usable) noexcept {
  if (!active_) return false;
  if (!started_) {
    started_ = true;
    first_mono_ns_ = f.mono_ns;
  }
  if (!usable) return finish_if_due(f);
  ++n_;
  for (std::size_t i = 0; i < 3; ++i) {
    const double v[2] = {static_cast<double>(f.g[i]), static_cast<double>(f.h[i])};
    for (std::size_t k = 0; k < 2; ++k) {
      sum_[3 * k + i] += v[k];
      sum_sq_[3 * k + i] += v[k] * v[k];
    }
  }
  if (f.temperature != drivers::kNoTemperature) {
    ++nt_;
    temp_sum_ += static_cast<double>(f.temperature) / 100.0;
  }
  if (f.status & 0x0001u) ++saturated_;  // the tools' "a value was clipped" bit
  return finish_if_due(f);
}

bool RawAverager::finish_if_due(const drivers::RawFrame& f) noexcept {
  const double span = static_cast<double>(f.mono_ns - first_mono_ns_) * 1e-9;
  if (span < seconds_ || n_ == 0) return false;
  RawAverage& r = result_;
  r.request_id = request_id_;
  r.frames = n_;
  r.seconds = span;
  const double n = static_cast<double>(n_);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t k = 0; k < 2; ++k) {
      const double mean = sum_[3 * k + i] / n;
      const double var = n > 1 ? (sum_sq_[3 * k + i] - n * mean * mean) / (n - 1) : 0.0;
      (k == 0 ? r.g : r.h)[i] = mean;
      (k == 0 ? r.g_sd : r.h_sd)[i] = std::sqrt(var > 0 ? var : 0.0);
    }
  }
  r.temperature_frames = nt_;
  r.temperature_c = nt_ ? temp_sum_ / static_cast<double>(nt_) : 0.0;
  r.saturated_frames = saturated_;
  r.last_utc_ns = f.utc_ns;
  active_ = false;
  return true;
}

std::size_t format_average(const RawAverage& a, char* buf, std::size_t cap) noexcept {
  text::JsonWriter w(buf, cap);
  w.begin().field("class", "AVERAGE").field("id", a.request_id);
  char utc[text::kUtcTextMax];
  w.field("time", std::string_view(utc, text::format_utc_time(a.last_utc_ns, text::UtcForm::iso_micro, utc)));
  w.field("frames", a.frames).field("seconds", a.seconds, 3);
  const auto triple = [&w](std::string_view key, const std::array<double, 3>& v, int decimals) {
    w.array(key);
    for (const double x : v) w.element(x, decimals);
    w.end_array();
  };
  triple("g", a.g, 3);
  triple("h", a.h, 3);
  triple("g_sd", a.g_sd, 3);
  triple("h_sd", a.h_sd, 3);
  if (a.temperature_frames > 0)
    w.field("temp_c", a.temperature_c, 3);
  else
    w.null_field("temp_c");
  w.field("saturated_frames", a.saturated_frames);
  w.end();
  return w.finish_line();
}

}  // namespace mwd::daemon
