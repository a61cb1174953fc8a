// The survey record: one JSON line with a CRC-32, every field round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/crc32.hpp"
#include "survey_log/survey_record.hpp"
#include "tests/survey_log/sample_surveys.hpp"

namespace mwd::survey_log {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Appends a valid checksum member to body (which ends with ',').
std::string with_crc(const std::string& body) {
  char tail[32];
  std::snprintf(tail, sizeof tail, "\"crc32\":\"%08x\"}\n", crc32(body));
  return body + tail;
}

// The line without its checksum member, for re-signing edited lines.
std::string body_of(const std::string& line) { return line.substr(0, line.rfind("\"crc32\":")); }

StationSurvey every_field_set() {
  StationSurvey s;
  s.id = 18'446'744'073'709'551'000ull;  // near the top of uint64: no double on the way
  s.utc_ns = 1'782'971'200'123'456'789;
  s.trigger = SurveyTrigger::command;
  s.md_m = 2345.6789;
  s.frames = 4'000'000'000u;
  s.g = Eigen::Vector3d(-0.1234564, 0.9876543, 0.0000014);
  s.h = Eigen::Vector3d(-12345.6789, 23456.7891, -34567.8912);
  s.inclination_deg = 87.65432;
  s.azimuth_defined = true;
  s.azimuth_raw_deg = 359.99991;
  s.azimuth_vector_deg = 123.45678;
  s.azimuth_compensated_deg = 234.56789;
  s.azimuth_true_deg = 235.67891;
  s.azimuth_grid_deg = 234.98765;
  s.toolface_deg = -179.12345;
  s.toolface_kind = ToolfaceKind::magnetic;
  s.total_gravity = 1.0012345;
  s.total_field = 50123.4567;
  s.dip_deg = -67.89012;
  s.qc.gravity = {true, true, 1.0012345, 1.0, 0.003};
  s.qc.field = {true, false, 50535.555, 50123.456, 300.0};
  s.qc.dip = {false, true, 1.5, 2.5, 0.45};
  s.model = CorrectionModel::vector_polynomial;
  s.fit_id = 42;
  const std::string_view cal = "MWD-4471-20261217-5E039987";
  std::copy(cal.begin(), cal.end(), s.calibration_id.begin());
  s.temperature_c = 143.27;
  s.calibration_out_of_range = false;
  s.calibration_expired = true;
  return s;
}

void expect_same(const StationSurvey& a, const StationSurvey& b) {
  constexpr double angle = 0.5e-4, nt = 0.5e-2, g = 0.5e-6, m = 0.5e-3;
  auto near_or_nan = [](double x, double y, double tol) {
    return (std::isnan(x) && std::isnan(y)) || std::abs(x - y) <= tol * (1 + 1e-9);
  };
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.utc_ns, b.utc_ns);
  EXPECT_EQ(a.trigger, b.trigger);
  EXPECT_TRUE(near_or_nan(a.md_m, b.md_m, m)) << a.md_m << " vs " << b.md_m;
  EXPECT_EQ(a.frames, b.frames);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(near_or_nan(a.g[i], b.g[i], g)) << "g" << i << ": " << a.g[i] << " vs " << b.g[i];
    EXPECT_TRUE(near_or_nan(a.h[i], b.h[i], nt)) << "h" << i << ": " << a.h[i] << " vs " << b.h[i];
  }
  EXPECT_TRUE(near_or_nan(a.inclination_deg, b.inclination_deg, angle));
  EXPECT_EQ(a.azimuth_defined, b.azimuth_defined);
  EXPECT_TRUE(near_or_nan(a.azimuth_raw_deg, b.azimuth_raw_deg, angle));
  EXPECT_TRUE(near_or_nan(a.azimuth_vector_deg, b.azimuth_vector_deg, angle))
      << a.azimuth_vector_deg << " vs " << b.azimuth_vector_deg;
  EXPECT_TRUE(near_or_nan(a.azimuth_compensated_deg, b.azimuth_compensated_deg, angle));
  EXPECT_TRUE(near_or_nan(a.azimuth_true_deg, b.azimuth_true_deg, angle));
  EXPECT_TRUE(near_or_nan(a.azimuth_grid_deg, b.azimuth_grid_deg, angle));
  EXPECT_TRUE(near_or_nan(a.toolface_deg, b.toolface_deg, angle));
  EXPECT_EQ(a.toolface_kind, b.toolface_kind);
  EXPECT_TRUE(near_or_nan(a.total_gravity, b.total_gravity, g));
  EXPECT_TRUE(near_or_nan(a.total_field, b.total_field, nt));
  EXPECT_TRUE(near_or_nan(a.dip_deg, b.dip_deg, angle));
  const QcCheck* ca[] = {&a.qc.gravity, &a.qc.field, &a.qc.dip};
  const QcCheck* cb[] = {&b.qc.gravity, &b.qc.field, &b.qc.dip};
  const double tol[] = {g, nt, angle};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(ca[i]->checked, cb[i]->checked) << "check " << i;
    EXPECT_EQ(ca[i]->pass, cb[i]->pass) << "check " << i;
    EXPECT_TRUE(near_or_nan(ca[i]->value, cb[i]->value, tol[i])) << "check " << i;
    EXPECT_TRUE(near_or_nan(ca[i]->reference, cb[i]->reference, tol[i])) << "check " << i;
    EXPECT_TRUE(near_or_nan(ca[i]->limit, cb[i]->limit, tol[i])) << "check " << i;
  }
  EXPECT_EQ(a.qc.pass(), b.qc.pass());
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.fit_id, b.fit_id);
  EXPECT_EQ(a.calibration(), b.calibration());
  EXPECT_TRUE(near_or_nan(a.temperature_c, b.temperature_c, 0.5e-2)) << a.temperature_c << " vs " << b.temperature_c;
  EXPECT_EQ(a.calibration_out_of_range, b.calibration_out_of_range);
  EXPECT_EQ(a.calibration_expired, b.calibration_expired);
}

TEST(SurveyCrc32, IsTheStandardIeeeCrc) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0x00000000u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(crc32(std::string_view("\0", 1)), 0xD202EF8Du);
}

TEST(SurveyRecord, EveryFieldRoundTrips) {
  const StationSurvey s = every_field_set();
  const std::string line = survey_to_json_line(s);
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "one line, one newline";
  const SurveyLineParse p = parse_survey_line(line);
  ASSERT_TRUE(p.survey) << p.error << "\n" << line;
  expect_same(s, *p.survey);
  EXPECT_FALSE(p.survey->qc.pass());
}

TEST(SurveyRecord, NaNDepthAndVectorAzimuthAreNullAndComeBackAsNaN) {
  StationSurvey s = every_field_set();
  s.md_m = kNaN;
  s.azimuth_vector_deg = kNaN;
  const std::string line = survey_to_json_line(s);
  EXPECT_NE(line.find("\"md_m\":null"), std::string::npos) << line;
  EXPECT_NE(line.find("\"azimuth_vector_deg\":null"), std::string::npos) << line;
  const SurveyLineParse p = parse_survey_line(line);
  ASSERT_TRUE(p.survey) << p.error;
  EXPECT_TRUE(std::isnan(p.survey->md_m));
  EXPECT_TRUE(std::isnan(p.survey->azimuth_vector_deg));
  // Any other non-finite number is not JSON either: null, then NaN.
  s.inclination_deg = std::numeric_limits<double>::infinity();
  const SurveyLineParse q = parse_survey_line(survey_to_json_line(s));
  ASSERT_TRUE(q.survey) << q.error;
  EXPECT_TRUE(std::isnan(q.survey->inclination_deg));
}

TEST(SurveyRecord, EveryEnumValueAndSampleRoundTrips) {
  for (std::uint64_t id = 1; id <= 60; ++id) {
    const StationSurvey s = testing::sample_survey(id);
    const std::string line = survey_to_json_line(s);
    const SurveyLineParse p = parse_survey_line(line);
    ASSERT_TRUE(p.survey) << "id " << id << ": " << p.error;
    expect_same(s, *p.survey);
    // Written again, the parsed survey gives the very same bytes.
    EXPECT_EQ(survey_to_json_line(*p.survey), line) << "id " << id;
  }
}

TEST(SurveyRecord, IsJsonWithTheDocumentedNamesAndTheCrcLast) {
  const std::string line = survey_to_json_line(every_field_set());
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  const std::vector<std::string> want = {"format",
                                         "version",
                                         "id",
                                         "utc",
                                         "utc_ns",
                                         "trigger",
                                         "md_m",
                                         "frames",
                                         "g",
                                         "h",
                                         "inclination_deg",
                                         "azimuth_defined",
                                         "azimuth_raw_deg",
                                         "azimuth_vector_deg",
                                         "azimuth_compensated_deg",
                                         "azimuth_true_deg",
                                         "azimuth_grid_deg",
                                         "toolface_deg",
                                         "toolface_kind",
                                         "total_gravity_g",
                                         "total_field_nt",
                                         "dip_deg",
                                         "qc",
                                         "model",
                                         "fit_id",
                                         "calibration",
                                         "crc32"};
  EXPECT_EQ(keys, want);
  EXPECT_EQ(j["format"], "mwdd-survey");
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["utc"], "2026-07-02T05:46:40.123Z");
  EXPECT_EQ(j["trigger"], "command");
  EXPECT_EQ(j["toolface_kind"], "magnetic");
  EXPECT_EQ(j["model"], "vector+polynomial");
  EXPECT_EQ(j["id"].get<std::uint64_t>(), 18'446'744'073'709'551'000ull);
  EXPECT_EQ(j["qc"]["pass"], false);
  EXPECT_EQ(j["qc"]["field"]["checked"], true);
  EXPECT_EQ(j["qc"]["field"]["pass"], false);
  EXPECT_DOUBLE_EQ(j["qc"]["field"]["value"].get<double>(), 50535.56);
  EXPECT_DOUBLE_EQ(j["azimuth_raw_deg"].get<double>(), 359.9999);
  EXPECT_DOUBLE_EQ(j["g"][2].get<double>(), 0.000001);
  // The checksum covers every byte before its member.
  const std::string body = body_of(line);
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", crc32(body));
  EXPECT_EQ(j["crc32"], hex);
  EXPECT_EQ(body.back(), ',');
}

// A record of version 1 (before calibration ids) reads with no calibration and
// writes back byte for byte: mwdd serves a record exactly as the log holds it.
TEST(SurveyRecord, AVersion1RecordReadsAndWritesBackUnchanged) {
  StationSurvey s = every_field_set();
  s.calibration_id.fill('\0');
  s.temperature_c = kNaN;
  s.calibration_expired = false;
  const std::string v1 = survey_to_json_line(s);
  EXPECT_NE(v1.find("\"version\":1,"), std::string::npos) << v1;
  EXPECT_EQ(v1.find("\"calibration\""), std::string::npos) << v1;
  const SurveyLineParse p = parse_survey_line(v1);
  ASSERT_TRUE(p.survey) << p.error;
  EXPECT_EQ(p.survey->calibration(), "");
  EXPECT_TRUE(std::isnan(p.survey->temperature_c));
  EXPECT_EQ(survey_to_json_line(*p.survey), v1);
  // A version-2 record must name its calibration.
  const std::string v2 = survey_to_json_line(every_field_set());
  const std::string body = v2.substr(0, v2.rfind("\"crc32\""));
  std::string emptied = body;
  emptied.replace(emptied.find("MWD-4471-20261217-5E039987"), 26, "");
  const SurveyLineParse e = parse_survey_line(with_crc(emptied));
  EXPECT_FALSE(e.survey);
  EXPECT_NE(e.error.find("calibration: \"id\" is empty"), std::string::npos) << e.error;
  EXPECT_NE(v2.find("\"calibration\":{\"id\":\"MWD-4471-20261217-5E039987\",\"temperature_c\":143.27,"
                    "\"out_of_range\":false,\"expired\":true}"),
            std::string::npos)
      << v2;
}

TEST(SurveyRecord, ParsesWithOrWithoutTheNewline) {
  std::string line = survey_to_json_line(every_field_set());
  EXPECT_TRUE(parse_survey_line(line).survey);
  line.pop_back();
  EXPECT_TRUE(parse_survey_line(line).survey);
}

TEST(SurveyRecord, AnyChangedByteIsCaught) {
  const std::string line = survey_to_json_line(testing::sample_survey(7));
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    for (const unsigned mask : {0x01u, 0x20u, 0x80u}) {
      std::string bad = line;
      bad[i] = static_cast<char>(static_cast<unsigned char>(bad[i]) ^ mask);
      const SurveyLineParse p = parse_survey_line(bad);
      EXPECT_FALSE(p.survey) << "byte " << i << " ^ " << int(mask) << " went unnoticed";
      EXPECT_FALSE(p.error.empty());
    }
  }
  std::string bad = line;
  bad.insert(40, " ");
  EXPECT_FALSE(parse_survey_line(bad).survey);
  EXPECT_NE(parse_survey_line(bad).error.find("checksum mismatch"), std::string::npos);
}

TEST(SurveyRecord, RejectsValidlySignedLinesThatAreNotSurveys) {
  const std::string good = body_of(survey_to_json_line(testing::sample_survey(3)));
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string b = good;
    const std::size_t at = b.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) b.replace(at, from.size(), to);
    return with_crc(b);
  };
  ASSERT_TRUE(parse_survey_line(with_crc(good)).survey);
  const struct {
    std::string from, to, reason;
  } cases[] = {
      {"\"version\":2", "\"version\":3", "version 3"},
      {"\"calibration\":{\"id\":", "\"calibration\":{\"id\":7,\"x\":", "calibration: \"id\""},
      {"\"format\":\"mwdd-survey\"", "\"format\":\"other\"", "format"},
      {"\"trigger\":\"still\"", "\"trigger\":\"maybe\"", "trigger"},
      {"\"model\":\"vector+polynomial\"", "\"model\":\"magic\"", "model"},
      {"\"toolface_kind\":\"magnetic\"", "\"toolface_kind\":\"x\"", "toolface_kind"},
      {"\"id\":3,", "\"id\":-3,", "\"id\""},
      {"\"id\":3,", "\"id\":3.5,", "\"id\""},
      {"\"id\":3,", "", "missing \"id\""},
      {"\"frames\":23", "\"frames\":5000000000", "frames"},
      {"\"azimuth_defined\":false", "\"azimuth_defined\":0", "azimuth_defined"},
      {"\"inclination_deg\":0.2000", "\"inclination_deg\":\"0.2\"", "inclination_deg"},
      {"\"g\":[", "\"g\":[1,", "\"g\""},
      {"\"checked\":true", "\"checked\":null", "qc.gravity"},
      {"\"utc_ns\":", "\"utc_ns\":1", "utc_ns"},  // too large for int64
  };
  for (const auto& c : cases) {
    const SurveyLineParse p = parse_survey_line(edited(c.from, c.to));
    EXPECT_FALSE(p.survey) << c.from << " -> " << c.to;
    EXPECT_NE(p.error.find(c.reason), std::string::npos) << c.from << " -> " << c.to << ": " << p.error;
  }
  // Signed, but not JSON, or not an object.
  EXPECT_FALSE(parse_survey_line(with_crc("{\"id\":,")).survey);
  EXPECT_FALSE(parse_survey_line(with_crc("[1,")).survey);
  EXPECT_FALSE(parse_survey_line("").survey);
  EXPECT_FALSE(parse_survey_line("\n").survey);
  // Upper-case hex is not what we write: refused, so no flip of a hex letter's case passes.
  std::string upper = with_crc(good);
  for (std::size_t i = upper.size() - 11; i < upper.size() - 3; ++i)
    upper[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(upper[i])));
  if (upper != with_crc(good)) {
    EXPECT_FALSE(parse_survey_line(upper).survey);
  }
}

TEST(SurveyRecord, UtcIsTheTimeInMilliseconds) {
  StationSurvey s = testing::sample_survey(1);
  s.utc_ns = -1;
  EXPECT_NE(survey_to_json_line(s).find("\"utc\":\"1969-12-31T23:59:59.999Z\",\"utc_ns\":-1,"), std::string::npos);
  s.utc_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_NE(survey_to_json_line(s).find("\"utc\":\"2262-04-11T23:47:16.854Z\""), std::string::npos);
}

}  // namespace
}  // namespace mwd::survey_log
