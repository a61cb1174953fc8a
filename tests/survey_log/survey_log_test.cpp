// SurveyLog: open, append, torn tails moved aside, corruption left alone,
// ids across restarts, and appends that fail. (Its header, the upgrade of a
// version-1 log and a damaged header: survey_log_upgrade_test.cpp.)
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "survey_log/survey_log.hpp"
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

std::vector<std::uint64_t> ids_of(const std::vector<StationSurvey>& v) {
  std::vector<std::uint64_t> ids;
  for (const auto& s : v) ids.push_back(s.id);
  return ids;
}

TEST(SurveyLog, NewLogAppendAndReopen) {
  ScratchDir dir;
  {
    SurveyLog log(dir.str());
    EXPECT_EQ(log.path(), dir.log().string());
    EXPECT_TRUE(std::filesystem::exists(dir.log()));
    EXPECT_TRUE(log.surveys_at_open().empty());
    EXPECT_EQ(log.next_id(), 1u);
    EXPECT_TRUE(log.open_report().warnings.empty());
    for (int i = 0; i < 3; ++i) {
      std::string error;
      ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
      EXPECT_TRUE(error.empty());
    }
    EXPECT_EQ(log.next_id(), 4u);
  }
  const std::string bytes = read_bytes(dir.log());
  EXPECT_FALSE(header_of(bytes).empty()) << "a new log begins with its header";
  EXPECT_EQ(records_of(bytes), sample_log(3).bytes);
  SurveyLog again(dir.str());
  EXPECT_EQ(again.log_id(), log_id_of(bytes));
  EXPECT_EQ(again.opened(), SurveyLogOpened::existing);
  EXPECT_EQ(ids_of(again.surveys_at_open()), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(again.next_id(), 4u);
  EXPECT_EQ(again.open_report().records, 3u);
  EXPECT_TRUE(again.torn_copy_path().empty());
}

TEST(SurveyLog, NextIdIsOneMoreThanTheHighestStored) {
  ScratchDir dir;
  write_bytes(dir.log(), sample_log(1, 5).bytes + sample_log(1, 9).bytes);
  SurveyLog log(dir.str());
  EXPECT_EQ(log.next_id(), 10u);
  std::string error;
  ASSERT_TRUE(log.append(sample_survey(20), error)) << error;
  EXPECT_EQ(log.next_id(), 21u);
}

TEST(SurveyLog, OpeningErrorsNameThePath) {
  ScratchDir dir;
  const std::string missing = dir.str() + "/no-such-dir";
  try {
    SurveyLog log(missing);
    FAIL() << "opened a log in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  write_bytes(dir.path() / "file", "x");
  EXPECT_THROW(SurveyLog((dir.path() / "file").string()), std::runtime_error);
  std::filesystem::create_directory(dir.log());  // surveys.jsonl is a directory
  try {
    SurveyLog log(dir.str());
    FAIL() << "opened a directory as the log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.log().string()), std::string::npos) << e.what();
  }
}

TEST(SurveyLog, OneWriterAtATime) {
  ScratchDir dir;
  SurveyLog first(dir.str());
  try {
    SurveyLog second(dir.str());
    FAIL() << "two writers on one log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
  SurveyLog moved = std::move(first);
  std::string error;
  EXPECT_TRUE(moved.append(sample_survey(1), error)) << error;
  EXPECT_FALSE(first.append(sample_survey(2), error));  // NOLINT(bugprone-use-after-move): moved-from
  EXPECT_FALSE(error.empty());
}

// Every possible cut of a 5-record log, as a crash mid-append could leave it.
TEST(SurveyLog, TornAtEveryByteRepairsOnlyTheTail) {
  const auto full = sample_log(5);
  for (std::size_t cut = 0; cut <= full.bytes.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    std::size_t complete = 0, boundary = 0;
    while (complete < full.line_ends.size() && full.line_ends[complete] <= cut) boundary = full.line_ends[complete++];
    ScratchDir dir;
    write_bytes(dir.log(), full.bytes.substr(0, cut));
    {
      SurveyLog log(dir.str());
      ASSERT_EQ(log.surveys_at_open().size(), complete);
      ASSERT_EQ(log.open_report().torn_tail_bytes, cut - boundary);
      ASSERT_EQ(log.open_report().corrupt_records, 0u);
      ASSERT_EQ(log.next_id(), complete + 1);
      const auto copies = dir.torn_copies();
      if (cut == boundary) {
        ASSERT_TRUE(copies.empty());
        ASSERT_TRUE(log.torn_copy_path().empty());
        ASSERT_TRUE(log.open_report().warnings.empty());
      } else {
        ASSERT_EQ(copies.size(), 1u);
        ASSERT_EQ(log.torn_copy_path(), copies[0].string());
        ASSERT_EQ(read_bytes(copies[0]), full.bytes.substr(boundary, cut - boundary));
        ASSERT_FALSE(log.open_report().warnings.empty());
        ASSERT_NE(log.open_report().warnings.back().find(copies[0].string()), std::string::npos);
      }
      // The complete lines are untouched (after the header the upgrade put
      // before them), the torn bytes gone.
      ASSERT_EQ(log.opened(), boundary > 0 ? SurveyLogOpened::upgraded : SurveyLogOpened::created);
      ASSERT_FALSE(header_of(read_bytes(dir.log())).empty());
      ASSERT_EQ(read_bytes(dir.log()), header_of(read_bytes(dir.log())) + full.bytes.substr(0, boundary));
      std::string error;
      ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
    }
    SurveyLog reopened(dir.str());
    ASSERT_EQ(reopened.surveys_at_open().size(), complete + 1);
    for (std::size_t i = 0; i <= complete; ++i) ASSERT_EQ(reopened.surveys_at_open()[i].id, i + 1);
    ASSERT_EQ(reopened.open_report().torn_tail_bytes, 0u);
    ASSERT_EQ(reopened.open_report().corrupt_records, 0u);
    ASSERT_EQ(reopened.next_id(), complete + 2);
    ASSERT_EQ(records_of(read_bytes(dir.log())), sample_log(complete + 1).bytes);
  }
}

// The same of a version-2 log: a cut inside the header leaves no record, so
// the header is a torn tail like any other and the log starts afresh; a cut
// after it keeps the log id. Every cut in and just after the header and at
// each record's end, and one in 37 elsewhere (the records' cuts are those
// of the test above).
TEST(SurveyLog, TornInAndAfterTheHeaderOfAVersion2Log) {
  const std::string header = sample_header();
  const auto records = sample_log(3);
  const std::string full = header + records.bytes;
  std::set<std::size_t> cuts;
  for (std::size_t cut = 0; cut <= header.size() + 2; ++cut) cuts.insert(cut);
  for (const std::size_t end : records.line_ends)
    for (const std::size_t cut : {end - 1, end, end + 1}) cuts.insert(std::min(header.size() + cut, full.size()));
  for (std::size_t cut = 0; cut <= full.size(); cut += 37) cuts.insert(cut);
  for (const std::size_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    ScratchDir dir;
    write_bytes(dir.log(), full.substr(0, cut));
    std::size_t complete = 0, boundary = header.size();
    while (complete < records.line_ends.size() && header.size() + records.line_ends[complete] <= cut)
      boundary = header.size() + records.line_ends[complete++];
    SurveyLog log(dir.str());
    ASSERT_EQ(log.surveys_at_open().size(), complete);
    ASSERT_EQ(log.open_report().corrupt_records, 0u);
    if (cut < header.size()) {
      ASSERT_EQ(log.opened(), SurveyLogOpened::created);
      ASSERT_NE(log.log_id(), testing::kSampleLogId);
      ASSERT_EQ(dir.torn_copies().size(), cut > 0 ? 1u : 0u);
      ASSERT_FALSE(header_of(read_bytes(dir.log())).empty());
      ASSERT_EQ(read_bytes(dir.log()), header_of(read_bytes(dir.log())));
    } else {
      ASSERT_EQ(log.opened(), SurveyLogOpened::existing);
      ASSERT_EQ(log.log_id(), testing::kSampleLogId);
      ASSERT_EQ(dir.torn_copies().size(), cut > boundary ? 1u : 0u);
      ASSERT_EQ(read_bytes(dir.log()), full.substr(0, boundary));
    }
    std::string error;
    ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
    ASSERT_EQ(log_id_of(read_bytes(dir.log())), log.log_id());
  }
}

TEST(SurveyLog, CorruptRecordInTheMiddleIsSkippedAndTheFileLeftAlone) {
  ScratchDir dir;
  auto log5 = sample_log(5);
  log5.bytes[log5.line_ends[1] + 100] ^= 0x10;  // record 3
  log5.bytes.insert(0, sample_header());        // a version-2 log: opened as it is
  write_bytes(dir.log(), log5.bytes);
  struct stat before {};
  ASSERT_EQ(::stat(dir.log().c_str(), &before), 0);
  {
    SurveyLog log(dir.str());
    EXPECT_EQ(ids_of(log.surveys_at_open()), (std::vector<std::uint64_t>{1, 2, 4, 5}));
    EXPECT_EQ(log.open_report().corrupt_records, 1u);
    EXPECT_EQ(log.open_report().torn_tail_bytes, 0u);
    ASSERT_EQ(log.open_report().warnings.size(), 1u);
    EXPECT_NE(log.open_report().warnings[0].find("line 4"), std::string::npos) << "the header is line 1";
    EXPECT_EQ(log.next_id(), 6u);
  }
  struct stat after {};
  ASSERT_EQ(::stat(dir.log().c_str(), &after), 0);
  EXPECT_EQ(read_bytes(dir.log()), log5.bytes);
  EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_TRUE(dir.torn_copies().empty());
  {
    SurveyLog log(dir.str());
    std::string error;
    ASSERT_TRUE(log.append(sample_survey(6), error)) << error;
  }
  EXPECT_EQ(read_bytes(dir.log()), log5.bytes + sample_log(1, 6).bytes);
  SurveyLog log(dir.str());
  EXPECT_EQ(ids_of(log.surveys_at_open()), (std::vector<std::uint64_t>{1, 2, 4, 5, 6}));
  EXPECT_EQ(log.open_report().corrupt_records, 1u);
}

TEST(SurveyLog, SecondTornTailOnTheSameSecondGetsItsOwnCopy) {
  ScratchDir dir;
  const auto log2 = sample_log(2);
  for (int round = 0; round < 2; ++round) {
    write_bytes(dir.log(), log2.bytes + "{\"format\"" + std::to_string(round));
    SurveyLog log(dir.str());
    EXPECT_EQ(log.surveys_at_open().size(), 2u);
  }
  EXPECT_EQ(dir.torn_copies().size(), 2u);
}

// A child process, because RLIMIT_FSIZE and SIGXFSZ are process-wide: the
// limit makes write() stop short (EFBIG) as a full disk would.
int append_against_file_size_limit(const std::string& dir, off_t allowed_extra) {
  std::signal(SIGXFSZ, SIG_IGN);
  SurveyLog log(dir);
  struct stat st {};
  if (::stat(log.path().c_str(), &st) != 0) return 10;
  const off_t size = st.st_size;
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit lim = old;
  lim.rlim_cur = static_cast<rlim_t>(size + allowed_extra);
  if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) return 11;
  std::string error;
  bool ok = true;
  try {
    ok = log.append(sample_survey(log.next_id()), error);
  } catch (...) {
    return 12;  // append must not throw
  }
  if (ok) return 13;
  if (error.find(log.path()) == std::string::npos || error.find("File too large") == std::string::npos) {
    std::fprintf(stderr, "error message: %s\n", error.c_str());
    return 14;
  }
  if (log.next_id() != 3) return 15;                                          // the id was not used up
  if (::stat(log.path().c_str(), &st) != 0 || st.st_size != size) return 16;  // partial line taken back
  if (::setrlimit(RLIMIT_FSIZE, &old) != 0) return 17;
  error.clear();
  if (!log.append(sample_survey(log.next_id()), error)) {
    std::fprintf(stderr, "second append: %s\n", error.c_str());
    return 18;
  }
  return 0;
}

TEST(SurveyLog, FailedAppendReturnsFalseWithAMessageAndLeavesNoFragment) {
  for (const off_t extra : {off_t{0}, off_t{100}, off_t{600}}) {
    SCOPED_TRACE("room for " + std::to_string(extra) + " bytes");
    ScratchDir dir;
    write_bytes(dir.log(), sample_log(2).bytes);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int code = 20;
      try {
        code = append_against_file_size_limit(dir.str(), extra);
      } catch (...) {
      }
      ::_exit(code);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "child died, status " << status;
    ASSERT_EQ(WEXITSTATUS(status), 0) << "see append_against_file_size_limit for the code";
    SurveyLog log(dir.str());
    EXPECT_EQ(ids_of(log.surveys_at_open()), (std::vector<std::uint64_t>{1, 2, 3}));
    EXPECT_EQ(log.open_report().corrupt_records, 0u);
    EXPECT_EQ(log.open_report().torn_tail_bytes, 0u);
    EXPECT_EQ(records_of(read_bytes(dir.log())), sample_log(3).bytes);
  }
}

TEST(SurveyLog, NoticesItsFileRemovedOrReplacedAndCarriesItsRecordsOver) {
  ScratchDir dir;
  SurveyLog log(dir.str());
  std::string error;
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(log.append(sample_survey(log.next_id()), error)) << error;
  EXPECT_FALSE(log.removed());
  write_bytes(dir.path() / "other", sample_log(1, 7).bytes);
  std::filesystem::rename(dir.path() / "other", dir.log());  // replaced
  EXPECT_TRUE(log.removed());
  std::filesystem::remove(dir.log());  // removed
  EXPECT_TRUE(log.removed());
  SurveyLog fresh(dir.str());
  EXPECT_FALSE(fresh.removed());
  EXPECT_NE(fresh.log_id(), log.log_id()) << "a new log, a new id";
  ASSERT_TRUE(fresh.carry_over(log, error)) << error;
  EXPECT_FALSE(fresh.removed());
  EXPECT_EQ(fresh.next_id(), 3u);
  // The removed log's header and records: its surveys keep their identity.
  EXPECT_EQ(fresh.log_id(), log.log_id());
  const std::string carried = read_bytes(dir.log());
  EXPECT_EQ(log_id_of(carried), log.log_id());
  EXPECT_EQ(records_of(carried), sample_log(2).bytes);
  EXPECT_EQ(fresh.size(), sample_log(2).bytes.size());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "surveys.jsonl.new"));
  EXPECT_FALSE(fresh.carry_over(log, error)) << "only into an empty log";
  EXPECT_EQ(read_bytes(dir.log()), carried);
  ASSERT_TRUE(fresh.append(sample_survey(fresh.next_id()), error)) << error;
  EXPECT_EQ(records_of(read_bytes(dir.log())), sample_log(3).bytes);
}

}  // namespace
}  // namespace mwd::survey_log
