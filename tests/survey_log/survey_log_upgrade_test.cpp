// SurveyLog and the log's identity: a new log gets a header with a fresh log
// id, reopening keeps it, a version-1 log is upgraded once with its records
// byte for byte, an upgrade that cannot be written leaves the log as it was,
// and a damaged header is reported and the log left alone.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <regex>

#include "survey_log/log_id.hpp"
#include "survey_log/survey_log.hpp"
#include "survey_log/survey_log_header.hpp"
#include "tests/survey_log/log_test_util.hpp"

namespace mwd::survey_log {
namespace {

using testing::header_of;
using testing::log_id_of;
using testing::read_bytes;
using testing::records_of;
using testing::sample_header;
using testing::sample_log;
using testing::sample_survey;
using testing::ScratchDir;
using testing::write_bytes;

std::vector<std::string> names(std::initializer_list<const char*> l) { return {l.begin(), l.end()}; }

TEST(SurveyLogIdentity, ANewLogBeginsWithAHeaderAndAUuidV4) {
  ScratchDir dir;
  std::string id;
  {
    SurveyLog log(dir.str());
    EXPECT_EQ(log.opened(), SurveyLogOpened::created);
    id = log.log_id();
    EXPECT_TRUE(
        std::regex_match(id, std::regex("^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$")))
        << id;
    EXPECT_EQ(log.size(), 0u) << "no records yet";
    EXPECT_EQ(log.next_id(), 1u);
    EXPECT_TRUE(log.open_report().warnings.empty());
  }
  const std::string bytes = read_bytes(dir.log());
  const SurveyLogHeaderParse h = parse_survey_log_header(bytes);
  ASSERT_TRUE(h.header) << h.error << ": " << bytes;
  EXPECT_EQ(h.header->log_id, id);
  EXPECT_EQ(bytes, survey_log_header_line(*h.header)) << "the header line and nothing else";
  EXPECT_EQ(
      bytes.rfind("{\"format\":\"mwdd-survey-log\",\"version\":2,\"log_id\":\"" + id + "\",\"created_utc\":\"", 0), 0u);
  EXPECT_EQ(dir.names(), names({"surveys.jsonl"})) << "nothing left beside it";
  // Another log elsewhere has another id.
  ScratchDir other;
  EXPECT_NE(SurveyLog(other.str()).log_id(), id);
}

TEST(SurveyLogIdentity, ReopeningKeepsTheIdAndTheHeaderIsNeverRewritten) {
  ScratchDir dir;
  std::string id, header;
  {
    SurveyLog log(dir.str());
    id = log.log_id();
    header = read_bytes(dir.log());
    std::string error;
    ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
  }
  for (int round = 0; round < 3; ++round) {
    SurveyLog log(dir.str());
    EXPECT_EQ(log.opened(), SurveyLogOpened::existing);
    EXPECT_EQ(log.log_id(), id);
    EXPECT_EQ(log.open_report().header, SurveyLogHeaderState::valid);
    EXPECT_EQ(log.open_report().log_id, id);
    EXPECT_EQ(log.next_id(), 2u + static_cast<unsigned>(round));
    std::string error;
    ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
  }
  const std::string bytes = read_bytes(dir.log());
  EXPECT_EQ(bytes, header + sample_log(4).bytes);
}

TEST(SurveyLogIdentity, AVersion1LogIsUpgradedOnceWithItsRecordsByteIdentical) {
  ScratchDir dir;
  const auto v1 = sample_log(4);
  const std::string torn = sample_log(1, 5).bytes.substr(0, 250);
  write_bytes(dir.log(), v1.bytes + torn);
  ASSERT_EQ(::chmod(dir.log().c_str(), 0600), 0);
  std::string id;
  {
    SurveyLog log(dir.str());
    EXPECT_EQ(log.opened(), SurveyLogOpened::upgraded);
    EXPECT_EQ(log.open_report().header, SurveyLogHeaderState::none) << "what the file had";
    id = log.log_id();
    EXPECT_TRUE(is_log_id(id)) << id;
    EXPECT_EQ(log.surveys_at_open().size(), 4u);
    EXPECT_EQ(log.next_id(), 5u);
    EXPECT_EQ(log.size(), v1.bytes.size());
    // The torn tail as before: copied aside and not carried into the new file.
    ASSERT_EQ(dir.torn_copies().size(), 1u);
    EXPECT_EQ(read_bytes(dir.torn_copies()[0]), torn);
    const std::string bytes = read_bytes(dir.log());
    EXPECT_EQ(log_id_of(bytes), id);
    EXPECT_EQ(bytes, header_of(bytes) + v1.bytes) << "the header, then the old records byte for byte";
    struct stat st {};
    ASSERT_EQ(::stat(dir.log().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << "the old file's mode";
    EXPECT_FALSE(log.removed()) << "appends go to the upgraded file";
    std::string error;
    ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
    EXPECT_EQ(records_of(read_bytes(dir.log())), sample_log(5).bytes);
  }
  EXPECT_EQ(dir.torn_copies().size(), 1u);
  EXPECT_EQ(dir.names().size(), 2u) << "the log and the torn copy: no surveys.jsonl.new left";
  SurveyLog again(dir.str());
  EXPECT_EQ(again.opened(), SurveyLogOpened::existing) << "upgraded once";
  EXPECT_EQ(again.log_id(), id);
  EXPECT_EQ(again.surveys_at_open().size(), 5u);
}

TEST(SurveyLogIdentity, AnEmptyVersion1LogGetsAHeader) {
  ScratchDir dir;
  write_bytes(dir.log(), "");
  SurveyLog log(dir.str());
  EXPECT_EQ(log.opened(), SurveyLogOpened::created);
  EXPECT_EQ(read_bytes(dir.log()), header_of(read_bytes(dir.log())));
  EXPECT_EQ(log_id_of(read_bytes(dir.log())), log.log_id());
}

// Something in the way of surveys.jsonl.new: the upgrade cannot be written.
TEST(SurveyLogIdentity, AnUpgradeThatCannotBeWrittenLeavesTheLogAsItWas) {
  ScratchDir dir;
  const auto v1 = sample_log(3);
  write_bytes(dir.log(), v1.bytes);
  std::filesystem::create_directory(dir.path() / "surveys.jsonl.new");
  struct stat before {};
  ASSERT_EQ(::stat(dir.log().c_str(), &before), 0);
  try {
    SurveyLog log(dir.str());
    FAIL() << "opened a log it could not upgrade";
  } catch (const SurveyLogInUse&) {
    FAIL() << "not a lock problem";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot upgrade survey log " + dir.log().string() + " to format version 2"), std::string::npos)
        << what;
    EXPECT_NE(what.find("without a log id"), std::string::npos) << what;
  }
  struct stat after {};
  ASSERT_EQ(::stat(dir.log().c_str(), &after), 0);
  EXPECT_EQ(read_bytes(dir.log()), v1.bytes) << "nothing written to the log";
  EXPECT_EQ(after.st_ino, before.st_ino);
  // Once the way is clear, the next open upgrades it.
  std::filesystem::remove(dir.path() / "surveys.jsonl.new");
  SurveyLog log(dir.str());
  EXPECT_EQ(log.opened(), SurveyLogOpened::upgraded);
  EXPECT_EQ(records_of(read_bytes(dir.log())), v1.bytes);
}

// A full disk (RLIMIT_FSIZE stands in: write() stops short as on a full
// disk), in a child because the limit is process-wide.
int open_against_file_size_limit(const std::string& dir, rlim_t limit) {
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit lim{};
  ::getrlimit(RLIMIT_FSIZE, &lim);
  lim.rlim_cur = limit;
  if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) return 11;
  try {
    SurveyLog log(dir);
    return 12;  // opened: it must not be, without its header
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.find("cannot upgrade") == std::string::npos || what.find("File too large") == std::string::npos) {
      std::fprintf(stderr, "message: %s\n", e.what());
      return 13;
    }
  }
  return 0;
}

TEST(SurveyLogIdentity, AnUpgradeOnAFullDiskLeavesTheLogAsItWasAndNothingBeside) {
  ScratchDir dir;
  const auto v1 = sample_log(3);
  write_bytes(dir.log(), v1.bytes);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int code = 20;
    try {
      code = open_against_file_size_limit(dir.str(), static_cast<rlim_t>(v1.bytes.size()));
    } catch (...) {
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child died, status " << status;
  ASSERT_EQ(WEXITSTATUS(status), 0) << "see open_against_file_size_limit for the code";
  EXPECT_EQ(read_bytes(dir.log()), v1.bytes);
  EXPECT_EQ(dir.names(), names({"surveys.jsonl"})) << "the partial surveys.jsonl.new is removed";
}

TEST(SurveyLogIdentity, ADamagedHeaderIsReportedAndTheLogLeftAlone) {
  for (const std::size_t at : {std::size_t{3}, std::size_t{60}, std::size_t{100}}) {
    SCOPED_TRACE("byte " + std::to_string(at) + " of the header changed");
    ScratchDir dir;
    std::string bytes = sample_header() + sample_log(3).bytes + "{\"format\":\"mwdd-sur";  // and a torn tail
    bytes[at] = static_cast<char>(bytes[at] ^ 0x02);
    write_bytes(dir.log(), bytes);
    struct stat before {};
    ASSERT_EQ(::stat(dir.log().c_str(), &before), 0);
    try {
      SurveyLog log(dir.str());
      FAIL() << "opened a log whose header is damaged";
    } catch (const SurveyLogHeaderDamaged& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(dir.log().string()), std::string::npos) << what;
      EXPECT_NE(what.find("log id is unknown"), std::string::npos) << what;
      EXPECT_NE(what.find("nothing is appended"), std::string::npos) << what;
      EXPECT_NE(what.find("Move it aside"), std::string::npos) << what;
    }
    struct stat after {};
    ASSERT_EQ(::stat(dir.log().c_str(), &after), 0);
    EXPECT_EQ(read_bytes(dir.log()), bytes) << "not upgraded, not repaired: left as it is";
    EXPECT_EQ(after.st_ino, before.st_ino);
    EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
    EXPECT_EQ(dir.names(), names({"surveys.jsonl"}));
    // Read by the reader (mwdctl surveys): reported, the records listed, no id.
    const SurveyLogContents c = read_survey_log(bytes);
    EXPECT_EQ(c.report.header, SurveyLogHeaderState::damaged);
    EXPECT_TRUE(c.report.log_id.empty());
    EXPECT_EQ(c.surveys.size(), 3u);
    EXPECT_EQ(c.report.corrupt_records, 1u);
    ASSERT_FALSE(c.report.warnings.empty());
    EXPECT_NE(c.report.warnings[0].find("line 1"), std::string::npos) << c.report.warnings[0];
    // Moved aside, as the message says: a new log with a new id.
    std::filesystem::rename(dir.log(), dir.path() / "surveys.jsonl.damaged");
    SurveyLog fresh(dir.str());
    EXPECT_EQ(fresh.opened(), SurveyLogOpened::created);
    EXPECT_NE(fresh.log_id(), testing::kSampleLogId);
  }
}

// A first line that is neither a header nor a record, with lines after it:
// a damaged header, or the damaged first record of a version-1 log. Nobody
// can tell, so it is not upgraded (which would give its records a new id).
TEST(SurveyLogIdentity, AnUnreadableFirstLineIsTakenForADamagedHeader) {
  ScratchDir dir;
  auto v1 = sample_log(3);
  v1.bytes[40] = static_cast<char>(v1.bytes[40] ^ 0x01);
  write_bytes(dir.log(), v1.bytes);
  EXPECT_THROW(SurveyLog log(dir.str()), SurveyLogHeaderDamaged);
  EXPECT_EQ(read_bytes(dir.log()), v1.bytes);
}

}  // namespace
}  // namespace mwd::survey_log
