#include "daemon/fit_state.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "core/angles.hpp"

#include "daemon/state_store.hpp"
#include "tools/mwdctl/csv_table.hpp"
#include "tools/mwdctl/fit_command.hpp"

namespace mwd::daemon {
namespace {

FitState sample_state() {
  FitState s;
  s.fit.id = 42;
  s.fit.polynomial.order = 3;
  s.fit.polynomial.coefficients = {6.9, 17.4, 10.5, 1.0, 1.44, -0.08, 0.0};
  s.fit.station_inclination_deg = 90.0;
  s.fit.station_azimuth_deg = 30.0;
  s.fit.reference_mode = ReferenceMode::fixed;
  s.fit.reference_azimuth_deg = 30.0;
  s.fit.reference_given = true;
  s.fit.utc_ns = 1765000000123456789;
  s.fit.samples = 600;
  for (int k = 0; k < 12; ++k) {
    SectorMean m;
    m.toolface_deg = 30.0 * k + 0.3;
    m.azimuth_raw_deg = wrap_360(30.0 - s.fit.polynomial.evaluate_deg(m.toolface_deg) + 0.01 * k);
    m.inclination_deg = 90.0;
    m.count = 50;
    s.sectors.push_back(m);
  }
  return s;
}

TEST(FitState, RoundTripsExactly) {
  const FitState s = sample_state();
  const FitStateLoad back = parse_fit_state(serialize_fit_state(s));
  ASSERT_TRUE(back.state) << back.error;
  EXPECT_EQ(back.state->fit.id, 42u);
  EXPECT_EQ(back.state->fit.polynomial.coefficients, s.fit.polynomial.coefficients);
  EXPECT_EQ(back.state->fit.utc_ns, s.fit.utc_ns);
  EXPECT_TRUE(back.state->fit.reference_given);
  ASSERT_EQ(back.state->sectors.size(), 12u);
  EXPECT_EQ(back.state->sectors[5].azimuth_raw_deg, s.sectors[5].azimuth_raw_deg);
}

TEST(FitState, EveryTruncationAndEveryFlippedByteIsRejected) {
  const std::string good = serialize_fit_state(sample_state());
  for (std::size_t n = 0; n < good.size(); ++n) {
    const FitStateLoad r = parse_fit_state(std::string_view(good).substr(0, n));
    ASSERT_FALSE(r.state) << "truncated at " << n;
    ASSERT_FALSE(r.error.empty());
  }
  for (std::size_t i = 0; i < good.size(); i += 7) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x20);
    if (bad == good) continue;
    EXPECT_FALSE(parse_fit_state(bad).state) << "flipped byte " << i;
  }
}

TEST(FitState, CarriesTheVectorSolutionTheFitWasMadeOn) {
  FitState s = sample_state();
  VectorSolution v;
  v.valid = true;
  v.id = 7;
  v.bias = Eigen::Vector3d(4000.25, 6200.5, -2000.125);
  v.bias_sigma = Eigen::Vector3d(3.5, 4.25, 6.0);
  v.stations = 2;
  v.residual_rms = 27.5;
  v.utc_ns = 1'765'000'000'123'456'789;
  s.vector = v;
  s.fit.vector_id = 7;
  const auto back = parse_fit_state(serialize_fit_state(s));
  ASSERT_TRUE(back.state) << back.error;
  ASSERT_TRUE(back.state->vector);
  EXPECT_EQ(back.state->fit.vector_id, 7u);
  EXPECT_EQ(back.state->vector->id, 7u);
  EXPECT_EQ(back.state->vector->bias, v.bias);
  EXPECT_EQ(back.state->vector->bias_sigma, v.bias_sigma);
  EXPECT_EQ(back.state->vector->stations, 2);
  EXPECT_EQ(back.state->vector->utc_ns, v.utc_ns);

  // A fit made on a vector solution the file does not hold is refused.
  FitState orphan = sample_state();
  orphan.fit.vector_id = 9;
  const auto bad = parse_fit_state(serialize_fit_state(orphan));
  EXPECT_FALSE(bad.state);
  EXPECT_NE(bad.error.find("vector"), std::string::npos) << bad.error;
}

TEST(FitState, RefusesOtherFormatsAndVersions) {
  std::string doc = serialize_fit_state(sample_state());
  auto recrc = [](std::string body) {
    char line[32];
    std::snprintf(line, sizeof line, "#crc32=%08x\n", crc32(body));
    return body + line;
  };
  const std::string body = doc.substr(0, doc.rfind("#crc32="));
  std::string v4 = body;
  v4.replace(v4.find("\"version\": 3"), 12, "\"version\": 4");
  const auto r = parse_fit_state(recrc(v4));
  EXPECT_FALSE(r.state);
  EXPECT_NE(r.error.find("version"), std::string::npos) << r.error;

  // A version 1 file (before the vector model) is still read.
  std::string v1 = body;
  v1.replace(v1.find("\"version\": 3"), 12, "\"version\": 1");
  const auto old = parse_fit_state(recrc(v1));
  ASSERT_TRUE(old.state) << old.error;
  EXPECT_EQ(old.state->calibration_id, "") << "version 1 and 2 files name no calibration";
  EXPECT_EQ(old.state->fit.vector_id, 0u);
  EXPECT_FALSE(old.state->vector);
  EXPECT_FALSE(parse_fit_state(recrc("{\"format\":\"other\"}\n")).state);
  EXPECT_FALSE(parse_fit_state(recrc("not json\n")).state);
}

// The exported sector means refit to the same coefficients with mwdctl's fit.
TEST(FitState, SectorCsvRefitsToTheSameCoefficients) {
  FitState s = sample_state();
  // Coefficients as the daemon would have them: the fit of these sector means.
  std::vector<double> phi, delta;
  for (const auto& m : s.sectors) {
    phi.push_back(m.toolface_deg);
    delta.push_back(angle_diff(30.0, m.azimuth_raw_deg));
  }
  s.fit.polynomial = fit_trig_polynomial(phi, delta, 3).polynomial;
  tools::FitOptions o;
  o.angle = tools::AngleSource::limb;
  o.azimuth = tools::AzimuthSource::column;
  const auto groups = tools::run_fit(tools::CsvTable::parse(sectors_csv(s), "sectors.csv"), o);
  ASSERT_EQ(groups.size(), 1u);
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(groups[0].fit.polynomial.coefficients[i], s.fit.polynomial.coefficients[i], 1e-12);
}

class StateStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mwdd-state-" + std::to_string(::getpid()) + "-" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(StateStoreTest, WritesAtomicallyAndLoadsBack) {
  StateStore store(dir_.string(), StatePolicy{});
  std::string error;
  ASSERT_TRUE(store.offer(sample_state(), 1, error)) << error;
  EXPECT_EQ(store.writes(), 1u);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "fit.json.tmp"));
  StateStore again(dir_.string(), StatePolicy{});
  const auto loaded = again.load(0);
  ASSERT_TRUE(loaded.state);
  EXPECT_TRUE(loaded.warning.empty());
  EXPECT_EQ(loaded.state->fit.id, 42u);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "fit-sectors.csv"));
}

TEST_F(StateStoreTest, TruncatedFileAtEveryOffsetIsMovedAsideNotLoaded) {
  const std::string good = serialize_fit_state(sample_state());
  for (std::size_t n = 0; n < good.size(); ++n) {
    {
      std::ofstream f(dir_ / "fit.json", std::ios::binary | std::ios::trunc);
      f.write(good.data(), static_cast<std::streamsize>(n));
    }
    StateStore store(dir_.string(), StatePolicy{});
    const auto loaded = store.load(static_cast<std::int64_t>(n) * 1'000'000'000);
    ASSERT_FALSE(loaded.state) << n;
    ASSERT_FALSE(loaded.warning.empty()) << n;
    ASSERT_FALSE(std::filesystem::exists(dir_ / "fit.json")) << "not moved aside at " << n;
    ASSERT_TRUE(std::filesystem::exists(dir_ / ("fit.json.corrupt-" + std::to_string(n)))) << n;
  }
}

TEST_F(StateStoreTest, RateLimitsImmaterialChangesAndFlushesThem) {
  StatePolicy policy;
  policy.min_interval_s = 10.0;
  policy.max_interval_s = 60.0;
  policy.material_change_deg = 0.1;
  StateStore store(dir_.string(), policy);
  std::string error;
  FitState s = sample_state();
  constexpr std::int64_t kS = 1'000'000'000;
  ASSERT_TRUE(store.offer(s, 0, error));
  EXPECT_EQ(store.writes(), 1u);
  s.fit.polynomial.coefficients[1] += 0.01;  // immaterial
  s.fit.id = 43;
  store.offer(s, 5 * kS, error);
  store.offer(s, 30 * kS, error);
  EXPECT_EQ(store.writes(), 1u);
  EXPECT_TRUE(store.pending());
  EXPECT_FALSE(store.due(30 * kS));
  EXPECT_TRUE(store.due(61 * kS));
  ASSERT_TRUE(store.flush(61 * kS, error));
  EXPECT_EQ(store.writes(), 2u);
  // Material, but within min_interval: deferred, then due after it.
  s.fit.polynomial.coefficients[1] += 1.0;
  s.fit.id = 44;
  store.offer(s, 65 * kS, error);
  EXPECT_EQ(store.writes(), 2u);
  EXPECT_FALSE(store.due(66 * kS));
  EXPECT_TRUE(store.due(72 * kS));
  store.flush(72 * kS, error);
  StateStore reread(dir_.string(), policy);
  EXPECT_EQ(reread.load(0).state->fit.id, 44u);
}

TEST_F(StateStoreTest, AFailedWriteKeepsTheGoodFile) {
  StateStore store(dir_.string(), StatePolicy{});
  std::string error;
  ASSERT_TRUE(store.offer(sample_state(), 0, error));
  const auto before = std::filesystem::file_size(dir_ / "fit.json");
  std::filesystem::create_directory(dir_ / "fit.json.tmp");  // makes the next write fail
  FitState s = sample_state();
  s.fit.id = 99;
  s.fit.polynomial.coefficients[0] += 5.0;
  EXPECT_FALSE(store.offer(s, 3'600'000'000'000, error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(store.write_errors(), 1u);
  EXPECT_EQ(std::filesystem::file_size(dir_ / "fit.json"), before);
  StateStore reread(dir_.string(), StatePolicy{});
  EXPECT_EQ(reread.load(0).state->fit.id, 42u);
}

TEST_F(StateStoreTest, AFailedWriteIsRetriedAfterTheRetryIntervalNotAtEveryFit) {
  StatePolicy policy;
  policy.min_interval_s = 0.0;
  policy.retry_interval_s = 5.0;
  StateStore store(dir_.string(), policy);
  std::string error;
  constexpr std::int64_t kS = 1'000'000'000;
  ASSERT_TRUE(store.offer(sample_state(), 0, error));
  std::filesystem::create_directory(dir_ / "fit.json.tmp");  // the next writes fail
  FitState s = sample_state();
  s.fit.polynomial.coefficients[0] += 5.0;
  for (int i = 0; i < 4; ++i) {
    s.fit.id = 100 + static_cast<std::uint64_t>(i);
    store.offer(s, (10 + i) * kS, error);  // a new fit every second
  }
  EXPECT_TRUE(store.failing());
  EXPECT_EQ(store.write_errors(), 1u) << "a failing directory is tried once per retry interval";
  EXPECT_TRUE(store.pending());
  EXPECT_FALSE(store.due(14 * kS));
  EXPECT_TRUE(store.due(15 * kS));
  std::filesystem::remove(dir_ / "fit.json.tmp");
  ASSERT_TRUE(store.flush(15 * kS, error)) << error;
  EXPECT_FALSE(store.failing());
  EXPECT_FALSE(store.pending());
  StateStore reread(dir_.string(), policy);
  EXPECT_EQ(reread.load(0).state->fit.id, 103u) << "the latest fit offered is the one written";
}

TEST_F(StateStoreTest, ARemovedDirectoryIsCreatedAgain) {
  StatePolicy policy;
  policy.min_interval_s = 0.0;
  StateStore store(dir_.string() + "/sub", policy);
  std::string error;
  ASSERT_TRUE(store.offer(sample_state(), 0, error)) << error;
  std::filesystem::remove_all(dir_);
  FitState s = sample_state();
  s.fit.id = 77;
  s.fit.polynomial.coefficients[0] += 5.0;
  ASSERT_TRUE(store.offer(s, 1'000'000'000, error)) << error;
  EXPECT_FALSE(store.failing());
  StateStore reread(dir_.string() + "/sub", policy);
  EXPECT_EQ(reread.load(0).state->fit.id, 77u);
}

TEST_F(StateStoreTest, ADirectoryThatCannotBeCreatedIsAFailureWithTheReason) {
  StatePolicy policy;
  policy.min_interval_s = 0.0;
  StateStore store((dir_ / "file" / "state").string(), policy);
  std::ofstream(dir_ / "file") << "not a directory";
  std::string error;
  EXPECT_FALSE(store.offer(sample_state(), 0, error));
  EXPECT_NE(error.find("fit.json.tmp"), std::string::npos) << error;
  EXPECT_TRUE(store.failing());
  EXPECT_TRUE(store.pending());
}

}  // namespace
}  // namespace mwd::daemon
