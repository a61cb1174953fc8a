// Test helper: survey_log_sample [COUNT [FIRST_ID]] writes COUNT (default 6)
// sample survey lines, ids from FIRST_ID (default 1), to stdout.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "survey_log/survey_record.hpp"
#include "tests/survey_log/sample_surveys.hpp"

int main(int argc, char** argv) {
  const unsigned long count = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 6;
  const unsigned long first = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 1;
  for (unsigned long i = 0; i < count; ++i) {
    const std::string line = mwd::survey_log::survey_to_json_line(mwd::survey_log::testing::sample_survey(first + i));
    std::fwrite(line.data(), 1, line.size(), stdout);
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}
