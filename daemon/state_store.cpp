#include "daemon/state_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "daemon/base/atomic_file.hpp"
#include "daemon/state_directory.hpp"
#include "text/errno_text.hpp"

namespace mwd::daemon {

StateStore::StateStore(std::string directory, StatePolicy policy)
    : dir_(std::move(directory)),
      fit_path_(dir_ + "/fit.json"),
      sectors_path_(dir_ + "/fit-sectors.csv"),
      policy_(policy) {}

StateStore::Loaded StateStore::load(std::int64_t utc_ns) {
  Loaded out;
  std::ifstream in(fit_path_, std::ios::binary);
  if (!in) return out;  // no saved fit: a normal first start
  std::ostringstream ss;
  ss << in.rdbuf();
  FitStateLoad parsed = parse_fit_state(ss.str());
  if (parsed.state) {
    out.state = std::move(parsed.state);
    saved_ = out.state;
    written_once_ = true;
    return out;
  }
  const std::string aside = fit_path_ + ".corrupt-" + std::to_string(utc_ns / 1'000'000'000);
  if (::rename(fit_path_.c_str(), aside.c_str()) == 0)
    out.warning = fit_path_ + ": " + parsed.error + "; moved aside to " + aside + ", starting without a fit";
  else
    out.warning = fit_path_ + ": " + parsed.error + "; could not move it aside (" + text::errno_text(errno) +
                  "), starting without a fit";
  return out;
}

bool StateStore::material(const FitState& s) const noexcept {
  if (!saved_) return true;
  const ActiveFit& a = saved_->fit;
  const ActiveFit& b = s.fit;
  if (a.reference_given != b.reference_given || a.reference_mode != b.reference_mode) return true;
  if (std::abs(a.station_inclination_deg - b.station_inclination_deg) > 0.5) return true;
  if (std::abs(std::remainder(a.station_azimuth_deg - b.station_azimuth_deg, 360.0)) > 0.5) return true;
  for (int i = 0; i < 36; ++i) {
    const double phi = 10.0 * i;
    if (std::abs(a.polynomial.evaluate_deg(phi) - b.polynomial.evaluate_deg(phi)) > policy_.material_change_deg)
      return true;
  }
  return false;
}

bool StateStore::due(std::int64_t mono_ns) const noexcept {
  if (!pending_) return false;
  if (failing_) return static_cast<double>(mono_ns - failed_at_ns_) * 1e-9 >= policy_.retry_interval_s;
  const double since_s = static_cast<double>(mono_ns - last_write_ns_) * 1e-9;
  return !written_once_ || since_s >= policy_.max_interval_s ||
         (pending_material_ && since_s >= policy_.min_interval_s);
}

bool StateStore::write(const FitState& s, std::int64_t mono_ns, std::string& error) {
  const auto attempt = [&] {
    return write_file_atomically(fit_path_, serialize_fit_state(s), error) &&
           write_file_atomically(sectors_path_, sectors_csv(s), error);
  };
  bool ok = attempt();
  if (!ok && errno == ENOENT) {
    // The directory was removed while mwdd runs: create it again and retry.
    std::string mkdir_error;
    if (ensure_directory(dir_, mkdir_error))
      ok = attempt();
    else
      error += "; " + mkdir_error;
  }
  if (!ok) {
    ++write_errors_;
    pending_material_ = pending_material_ || material(s);
    pending_ = s;  // try again after the retry interval; the old good file is untouched
    failing_ = true;
    failed_at_ns_ = mono_ns;
    return false;
  }
  failing_ = false;
  ++writes_;
  saved_ = s;
  pending_.reset();
  pending_material_ = false;
  last_write_ns_ = mono_ns;
  written_once_ = true;
  return true;
}

bool StateStore::offer(const FitState& s, std::int64_t mono_ns, std::string& error) {
  const double since_s = static_cast<double>(mono_ns - last_write_ns_) * 1e-9;
  if (failing_) {  // a fit every few seconds must not turn into a write attempt every few seconds
    pending_material_ = pending_material_ || material(s);
    pending_ = s;
    ++deferred_;
    return due(mono_ns) ? write(s, mono_ns, error) : true;
  }
  if (!written_once_ || (material(s) && since_s >= policy_.min_interval_s) || since_s >= policy_.max_interval_s)
    return write(s, mono_ns, error);
  pending_material_ = pending_material_ || material(s);
  pending_ = s;
  ++deferred_;
  return true;
}

bool StateStore::flush(std::int64_t mono_ns, std::string& error) {
  if (!pending_) return true;
  const FitState s = *pending_;
  return write(s, mono_ns, error);
}

}  // namespace mwd::daemon
