// SurveyStore: the survey log through faults of the state directory. A log
// that cannot be opened refuses surveys (and does not stop the caller); a
// removed log is created again with the surveys it held; ids never go back.
// The log id: the log's own, kept across reopening and carrying over; empty
// (unknown) while the log cannot be opened, upgraded or its header is damaged.
#include "daemon/survey_store.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "survey_log/log_id.hpp"
#include "survey_log/survey_log_reader.hpp"
#include "survey_log/survey_record.hpp"

namespace mwd::daemon {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

class SurveyStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mwdd-surveys-" + std::to_string(::getpid()) + "-" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    state_ = dir_ / "state";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::uint64_t> ids_in_file() const {
    std::ifstream in(state_ / "surveys.jsonl", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::vector<std::uint64_t> ids;
    for (const StationSurvey& s : survey_log::read_survey_log(ss.str()).surveys) ids.push_back(s.id);
    return ids;
  }

  std::string file_bytes() const {
    std::ifstream in(state_ / "surveys.jsonl", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string log_id_in_file() const { return survey_log::read_survey_log(file_bytes()).report.log_id; }

  // A version-1 log (records only) of surveys 1..n.
  void write_version1_log(std::uint64_t n) const {
    std::filesystem::create_directories(state_);
    std::ofstream out(state_ / "surveys.jsonl", std::ios::binary);
    for (std::uint64_t id = 1; id <= n; ++id) {
      StationSurvey s = survey();
      s.id = id;
      out << survey_log::survey_to_json_line(s);
    }
  }

  static StationSurvey survey() {
    StationSurvey s;
    s.utc_ns = 1'782'971'200'000'000'000;
    s.frames = 100;
    s.inclination_deg = 45.0;
    return s;
  }

  std::filesystem::path dir_, state_;
};

TEST_F(SurveyStoreTest, CreatesTheDirectoryAndAppends) {
  SurveyStore store(state_.string());
  store.open(0);
  ASSERT_TRUE(store.is_open());
  std::string error;
  StationSurvey s = survey();
  ASSERT_TRUE(store.append(s, 0, error)) << error;
  EXPECT_EQ(s.id, 1u);
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1}));
}

TEST_F(SurveyStoreTest, ARemovedLogIsCreatedAgainWithTheSurveysItHeld) {
  SurveyStore store(state_.string());
  store.open(0);
  std::string error;
  for (int i = 0; i < 2; ++i) {
    StationSurvey s = survey();
    ASSERT_TRUE(store.append(s, 0, error)) << error;
  }
  const std::string id = store.log_id();
  std::filesystem::remove_all(state_);
  store.check(1 * kS);
  ASSERT_TRUE(std::filesystem::is_directory(state_));
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(store.log_id(), id) << "the surveys carried over keep their log id";
  EXPECT_EQ(log_id_in_file(), id);
  StationSurvey s = survey();
  ASSERT_TRUE(store.append(s, 2 * kS, error)) << error;
  EXPECT_EQ(s.id, 3u);
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST_F(SurveyStoreTest, ARemovedLogIsNoticedByTheNextAppendToo) {
  SurveyStore store(state_.string());
  store.open(0);
  std::string error;
  StationSurvey a = survey();
  ASSERT_TRUE(store.append(a, 0, error)) << error;
  std::filesystem::remove(state_ / "surveys.jsonl");  // the file only
  StationSurvey b = survey();
  ASSERT_TRUE(store.append(b, 0, error)) << error;
  EXPECT_EQ(b.id, 2u);
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1, 2})) << "not appended to the removed file";
}

TEST_F(SurveyStoreTest, UnusableAtStartRefusesSurveysThenRecovers) {
  std::filesystem::create_directories(dir_);
  std::ofstream(state_) << "a file where the state directory should be";
  SurveyStore store(state_.string(), 5.0);
  store.open(0);  // does not throw
  EXPECT_FALSE(store.is_open());
  std::string error;
  StationSurvey s = survey();
  EXPECT_FALSE(store.append(s, 1 * kS, error));
  EXPECT_NE(error.find(state_.string()), std::string::npos) << error;
  EXPECT_EQ(store.refused(), 1u);
  std::filesystem::remove(state_);
  store.check(2 * kS);  // within the retry interval of the append's attempt
  EXPECT_FALSE(store.is_open());
  store.check(7 * kS);
  ASSERT_TRUE(store.is_open());
  StationSurvey t = survey();
  ASSERT_TRUE(store.append(t, 7 * kS, error)) << error;
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{t.id}));
}

TEST_F(SurveyStoreTest, ALogThatCannotBeCreatedAgainRefusesThenKeepsTheRemovedSurveys) {
  SurveyStore store(state_.string());
  store.open(0);
  std::string error;
  for (int i = 0; i < 3; ++i) {
    StationSurvey s = survey();
    ASSERT_TRUE(store.append(s, 0, error)) << error;
  }
  // The directory replaced by a file: the log cannot be created again.
  std::filesystem::rename(state_, dir_ / "gone");
  std::ofstream(state_) << "x";
  StationSurvey refused = survey();
  EXPECT_FALSE(store.append(refused, 1 * kS, error));
  EXPECT_EQ(refused.id, 4u) << "the id it would have had, not one already in the log";
  std::filesystem::remove(state_);
  store.check(10 * kS);
  ASSERT_TRUE(store.is_open());
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1, 2, 3})) << "carried over from the removed log";
  StationSurvey next = survey();
  ASSERT_TRUE(store.append(next, 10 * kS, error)) << error;
  EXPECT_EQ(next.id, 4u);
}

TEST_F(SurveyStoreTest, AnotherProcessHoldingTheLogAtStartIsFatal) {
  std::filesystem::create_directories(state_);
  survey_log::SurveyLog holder(state_.string());
  SurveyStore store(state_.string());
  EXPECT_THROW(store.open(0), survey_log::SurveyLogInUse);
}

TEST_F(SurveyStoreTest, AnotherHolderLaterIsARefusalNotAThrow) {
  std::filesystem::create_directories(dir_);
  std::ofstream(state_) << "x";
  SurveyStore store(state_.string());
  store.open(0);
  ASSERT_FALSE(store.is_open());
  std::filesystem::remove(state_);
  std::filesystem::create_directories(state_);
  survey_log::SurveyLog holder(state_.string());
  std::string error;
  StationSurvey s = survey();
  EXPECT_NO_THROW(store.check(10 * kS));
  EXPECT_FALSE(store.append(s, 20 * kS, error));
  EXPECT_NE(error.find("in use"), std::string::npos) << error;
}

TEST_F(SurveyStoreTest, TheLogIdIsTheHeadersAndSurvivesARestart) {
  std::string id;
  {
    SurveyStore store(state_.string());
    store.open(0);
    id = store.log_id();
    EXPECT_TRUE(survey_log::is_log_id(id)) << id;
    EXPECT_EQ(log_id_in_file(), id);
    std::string error;
    StationSurvey s = survey();
    ASSERT_TRUE(store.append(s, 0, error)) << error;
  }
  SurveyStore again(state_.string());
  again.open(0);
  EXPECT_EQ(again.log_id(), id);
  EXPECT_EQ(again.next_id(), 2u);
}

TEST_F(SurveyStoreTest, AVersion1LogIsUpgradedAtOpenWithItsRecords) {
  write_version1_log(3);
  const std::string v1 = file_bytes();
  SurveyStore store(state_.string());
  store.open(0);
  ASSERT_TRUE(store.is_open());
  EXPECT_TRUE(survey_log::is_log_id(store.log_id()));
  const std::string bytes = file_bytes();
  ASSERT_GT(bytes.size(), v1.size());
  EXPECT_EQ(bytes.substr(bytes.size() - v1.size()), v1);
  EXPECT_EQ(log_id_in_file(), store.log_id());
  bool more = false;
  EXPECT_EQ(store.records_after(0, 10, more).size(), 3u);
  std::string error;
  StationSurvey s = survey();
  ASSERT_TRUE(store.append(s, 0, error)) << error;
  EXPECT_EQ(s.id, 4u);
}

// The upgrade cannot be written (surveys.jsonl.new is in the way, as a full
// or read-only directory would stop it): surveys are refused, nothing goes
// into the old log, the log id is unknown; then it is upgraded on a retry.
TEST_F(SurveyStoreTest, AnUpgradeThatFailsRefusesSurveysWithTheLogIdUnknown) {
  write_version1_log(2);
  const std::string v1 = file_bytes();
  std::filesystem::create_directory(state_ / "surveys.jsonl.new");
  SurveyStore store(state_.string(), 5.0);
  store.open(0);
  EXPECT_FALSE(store.is_open());
  EXPECT_TRUE(store.failing());
  EXPECT_EQ(store.log_id(), "") << "unknown, not made up";
  std::string error;
  StationSurvey s = survey();
  EXPECT_FALSE(store.append(s, 1 * kS, error));
  EXPECT_EQ(s.id, 3u) << "not an id the log already has";
  EXPECT_NE(error.find("upgrade"), std::string::npos) << error;
  EXPECT_EQ(file_bytes(), v1) << "nothing written";
  bool more = false;
  EXPECT_TRUE(store.records_after(0, 10, more).empty()) << "no records without their log id";
  std::filesystem::remove(state_ / "surveys.jsonl.new");
  store.check(10 * kS);
  ASSERT_TRUE(store.is_open());
  EXPECT_TRUE(survey_log::is_log_id(store.log_id()));
  EXPECT_EQ(log_id_in_file(), store.log_id());
  StationSurvey t = survey();
  ASSERT_TRUE(store.append(t, 10 * kS, error)) << error;
  EXPECT_EQ(t.id, 3u);
  EXPECT_EQ(ids_in_file(), (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST_F(SurveyStoreTest, ADamagedHeaderRefusesSurveysUntilTheLogIsMovedAside) {
  std::string id;
  {
    SurveyStore store(state_.string());
    store.open(0);
    id = store.log_id();
    std::string error;
    for (int i = 0; i < 2; ++i) {
      StationSurvey s = survey();
      ASSERT_TRUE(store.append(s, 0, error)) << error;
    }
  }
  std::string bytes = file_bytes();
  bytes[60] = static_cast<char>(bytes[60] ^ 0x01);  // inside the header's log id
  std::ofstream(state_ / "surveys.jsonl", std::ios::binary | std::ios::trunc) << bytes;
  SurveyStore store(state_.string(), 5.0);
  EXPECT_NO_THROW(store.open(0));
  EXPECT_FALSE(store.is_open());
  EXPECT_EQ(store.log_id(), "");
  std::string error;
  StationSurvey s = survey();
  EXPECT_FALSE(store.append(s, 1 * kS, error));
  EXPECT_NE(error.find("damaged"), std::string::npos) << error;
  EXPECT_EQ(file_bytes(), bytes) << "left as it is";
  store.check(10 * kS);
  EXPECT_FALSE(store.is_open()) << "still damaged";
  std::filesystem::rename(state_ / "surveys.jsonl", state_ / "surveys.jsonl.damaged");
  store.check(20 * kS);
  ASSERT_TRUE(store.is_open());
  EXPECT_TRUE(survey_log::is_log_id(store.log_id()));
  EXPECT_NE(store.log_id(), id) << "a new log";
  StationSurvey t = survey();
  ASSERT_TRUE(store.append(t, 20 * kS, error)) << error;
  EXPECT_EQ(t.id, 3u) << "ids go on";
}

}  // namespace
}  // namespace mwd::daemon
