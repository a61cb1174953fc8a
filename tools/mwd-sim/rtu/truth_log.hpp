// The CSV mwd-sim writes with --truth-log: one line per sample served, its
// register values beside the model's truth, and how the reply went out.
#pragma once

#include <cstdio>
#include <string>

#include "sim/tool_model.hpp"

namespace mwd::sim {

class TruthLog {
 public:
  explicit TruthLog(const std::string& path);  // throws std::system_error
  ~TruthLog();
  TruthLog(const TruthLog&) = delete;
  TruthLog& operator=(const TruthLog&) = delete;

  // reply: "ok", "crc-corrupted" or "after-noise".
  void write(double t_s, std::uint16_t counter, std::uint16_t status, const SimSample& s, const char* reply) noexcept;
  void flush() noexcept;

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace mwd::sim
