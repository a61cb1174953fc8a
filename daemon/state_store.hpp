// The state directory: the fit survives restarts. Writes are atomic (write a
// temporary file, fsync, rename, fsync the directory) and rate-limited so
// that a tool rotating for hours does not wear out the surface unit's flash.
// A write that fails (directory read-only, full, removed) keeps the fit
// pending and is tried again every retry interval; a removed directory is
// created again. The old good file is never touched by a failed write.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "daemon/fit_state.hpp"

namespace mwd::daemon {

struct StatePolicy {
  double min_interval_s = 10.0;      // never write more often than this
  double max_interval_s = 600.0;     // an unsaved fit is written at the latest after this
  double material_change_deg = 0.1;  // max |delta(phi)| difference that makes a change material
  double retry_interval_s = 5.0;     // after a failed write, the next attempt no sooner than this
};

class StateStore {
 public:
  StateStore(std::string directory, StatePolicy policy);

  struct Loaded {
    std::optional<FitState> state;
    std::string warning;  // set when a file was found but rejected (and moved aside)
  };
  // Reads the saved fit. A corrupt or truncated file is moved aside
  // (fit.json.corrupt-<utc seconds>) and reported, never loaded.
  Loaded load(std::int64_t utc_ns);

  // A new accepted fit. Writes it when the policy says so; otherwise keeps it pending.
  // Returns false with error when a write was attempted and failed.
  bool offer(const FitState& state, std::int64_t mono_ns, std::string& error);
  // Writes a pending fit now (shutdown, or the max interval elapsed).
  bool flush(std::int64_t mono_ns, std::string& error);
  // A pending fit should be written now: material and past min_interval, or past max_interval.
  bool due(std::int64_t mono_ns) const noexcept;

  const std::string& fit_path() const noexcept { return fit_path_; }
  const std::string& sectors_path() const noexcept { return sectors_path_; }
  std::uint64_t writes() const noexcept { return writes_; }
  std::uint64_t write_errors() const noexcept { return write_errors_; }
  std::uint64_t deferred() const noexcept { return deferred_; }
  bool pending() const noexcept { return pending_.has_value(); }
  // The last write attempt failed (cleared by the next one that succeeds).
  bool failing() const noexcept { return failing_; }

 private:
  bool write(const FitState& s, std::int64_t mono_ns, std::string& error);
  bool material(const FitState& s) const noexcept;

  std::string dir_, fit_path_, sectors_path_;
  StatePolicy policy_;
  std::optional<FitState> saved_, pending_;
  std::int64_t last_write_ns_ = 0;
  bool written_once_ = false;
  bool pending_material_ = false;
  bool failing_ = false;
  std::int64_t failed_at_ns_ = 0;
  std::uint64_t writes_ = 0, write_errors_ = 0, deferred_ = 0;
};

}  // namespace mwd::daemon
