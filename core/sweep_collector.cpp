#include "core/sweep_collector.hpp"

#include <algorithm>
#include <cmath>

#include "core/trig_polynomial.hpp"

namespace mwd {

std::optional<ConfigProblem> SweepConfig::check() const noexcept {
  if (auto p = check_whole_range(Setting::sweep_sectors, sectors, 3, kMaxSectors)) return p;
  if (auto p = check_whole_range(Setting::sweep_order, order, kMinTrigOrder, kMaxTrigOrder)) return p;
  if (trig_coefficient_count(order) > sectors) {
    ConfigProblem p;
    p.setting = Setting::sweep_order;
    p.bound = Bound::enough_sectors;
    p.value = order;
    p.lo = trig_coefficient_count(order);
    p.hi = sectors;
    return p;
  }
  if (auto p = check_at_least(Setting::sweep_min_samples_per_sector, min_samples_per_sector, 1)) return p;
  if (auto p =
          check_range(Setting::sweep_inclination_tolerance_deg, inclination_tolerance_deg, 0.0, 30.0, Ends::open_low))
    return p;
  if (auto p = check_range(Setting::sweep_gravity_tolerance, gravity_tolerance, 0.0, 0.5, Ends::open_low)) return p;
  return check_range(Setting::sweep_max_duration_s, max_duration_s, 0.0, 86400.0, Ends::open_low);
}

void SweepConfig::validate() const { throw_if(check()); }

const char* to_string(SweepEvent e) noexcept {
  switch (e) {
    case SweepEvent::added: return "added";
    case SweepEvent::complete: return "complete";
    case SweepEvent::ignored_bad_survey: return "ignored: bad survey";
    case SweepEvent::ignored_azimuth_undefined: return "ignored: azimuth undefined";
    case SweepEvent::restarted_inclination: return "restarted: inclination changed";
    case SweepEvent::restarted_gravity: return "restarted: total gravity not stable";
    case SweepEvent::restarted_timeout: return "restarted: sweep took too long";
    case SweepEvent::restarted_toolface_kind: return "restarted: toolface kind changed";
  }
  return "unknown";
}

SweepCollector::SweepCollector(const SweepConfig& config) : config_(config) { config_.validate(); }

int SweepCollector::sector_of(double toolface_deg) const noexcept {
  const double w = config_.sector_width_deg();
  const int i = static_cast<int>(std::floor((wrap_360(toolface_deg) + 0.5 * w) / w));
  return i % config_.sectors;
}

void SweepCollector::restart() noexcept {
  open_ = false;
  filled_ = 0;
  filled_mask_ = 0;
  samples_ = 0;
}

void SweepCollector::begin(const Survey& s, std::int64_t mono_ns) noexcept {
  for (int i = 0; i < config_.sectors; ++i) acc_[static_cast<std::size_t>(i)] = Accumulator{};
  open_ = true;
  filled_ = 0;
  filled_mask_ = 0;
  samples_ = 0;
  start_ns_ = mono_ns;
  inc_min_ = inc_max_ = s.inclination_deg;
  g_min_ = g_max_ = s.total_gravity;
  g_sum_ = 0.0;
  kind_ = s.toolface_kind;
}

void SweepCollector::bin(const Survey& s) noexcept {
  const int k = sector_of(s.toolface_deg);
  Accumulator& a = acc_[static_cast<std::size_t>(k)];
  a.toolface.add(s.toolface_deg);
  a.azimuth.add(s.azimuth_deg);
  a.inclination_sum += s.inclination_deg;
  ++samples_;
  g_sum_ += s.total_gravity;
  if (a.toolface.count() == config_.min_samples_per_sector) {
    ++filled_;
    if (k < 64) filled_mask_ |= std::uint64_t{1} << k;
  }
}

void SweepCollector::finish(std::int64_t mono_ns) noexcept {
  Sweep& w = last_;
  w.sectors = config_.sectors;
  w.samples = samples_;
  w.toolface_kind = kind_;
  w.start_mono_ns = start_ns_;
  w.end_mono_ns = mono_ns;
  w.total_gravity = g_sum_ / static_cast<double>(samples_);
  CircularMean az;
  double inc = 0.0;
  for (int i = 0; i < config_.sectors; ++i) {
    const Accumulator& a = acc_[static_cast<std::size_t>(i)];
    SectorMean& m = w.sector[static_cast<std::size_t>(i)];
    m.count = static_cast<std::uint32_t>(a.toolface.count());
    m.toolface_deg = a.toolface.mean_deg();
    m.azimuth_raw_deg = a.azimuth.mean_deg();
    m.inclination_deg = a.inclination_sum / static_cast<double>(m.count);
    az.add(m.azimuth_raw_deg);
    inc += m.inclination_deg;
  }
  w.inclination_deg = inc / config_.sectors;
  w.azimuth_raw_mean_deg = az.mean_deg();
  ++completed_;
  restart();
}

SweepEvent SweepCollector::add(const Survey& s, std::int64_t mono_ns) noexcept {
  if (!s.ok()) return SweepEvent::ignored_bad_survey;
  if (!s.azimuth_defined) return SweepEvent::ignored_azimuth_undefined;

  SweepEvent event = SweepEvent::added;
  if (!open_) {
    begin(s, mono_ns);
  } else {
    const double inc_lo = std::min(inc_min_, s.inclination_deg);
    const double inc_hi = std::max(inc_max_, s.inclination_deg);
    const double g_lo = std::min(g_min_, s.total_gravity);
    const double g_hi = std::max(g_max_, s.total_gravity);
    const double elapsed_s = static_cast<double>(mono_ns - start_ns_) * 1e-9;
    if (s.toolface_kind != kind_)
      event = SweepEvent::restarted_toolface_kind;
    else if (inc_hi - inc_lo > config_.inclination_tolerance_deg)
      event = SweepEvent::restarted_inclination;
    else if (g_hi - g_lo > config_.gravity_tolerance * g_hi)
      event = SweepEvent::restarted_gravity;
    else if (elapsed_s > config_.max_duration_s)
      event = SweepEvent::restarted_timeout;

    if (event != SweepEvent::added) {
      ++restarts_;
      begin(s, mono_ns);
    } else {
      inc_min_ = inc_lo;
      inc_max_ = inc_hi;
      g_min_ = g_lo;
      g_max_ = g_hi;
    }
  }
  bin(s);
  if (filled_ == config_.sectors) {
    finish(mono_ns);
    return SweepEvent::complete;
  }
  return event;
}

}  // namespace mwd
