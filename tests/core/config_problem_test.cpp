// Configuration problems in core's own terms: which setting, which bound,
// what value; ProcessorConfig::check() naming the right setting for each bad
// value, and validate() throwing the same words.
#include "core/config_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "core/frame_processor.hpp"

namespace mwd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ConfigProblem, EverySettingHasItsOwnName) {
  std::set<std::string> names;
  for (int i = 0; i < kSettingCount; ++i) {
    const std::string name = to_string(static_cast<Setting>(i));
    EXPECT_NE(name, "unknown") << i;
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  }
}

TEST(ConfigProblem, RangesIncludeOrExcludeTheirEnds) {
  const Setting s = Setting::station_hysteresis;
  EXPECT_FALSE(check_range(s, 0.0, 0.0, 1.0, Ends::closed));
  EXPECT_FALSE(check_range(s, 1.0, 0.0, 1.0, Ends::closed));
  EXPECT_TRUE(check_range(s, 0.0, 0.0, 1.0, Ends::open_low));
  EXPECT_FALSE(check_range(s, 1.0, 0.0, 1.0, Ends::open_low));
  EXPECT_FALSE(check_range(s, 0.0, 0.0, 1.0, Ends::open_high));
  EXPECT_TRUE(check_range(s, 1.0, 0.0, 1.0, Ends::open_high));
  EXPECT_TRUE(check_range(s, 0.0, 0.0, 1.0, Ends::open));
  EXPECT_TRUE(check_range(s, 1.0, 0.0, 1.0, Ends::open));
  EXPECT_FALSE(check_range(s, 0.5, 0.0, 1.0, Ends::open));
  EXPECT_TRUE(check_range(s, kNaN, 0.0, 1.0, Ends::closed)) << "a NaN is in no range";
  EXPECT_TRUE(check_range(s, kInf, 0.0, 1.0, Ends::closed));
}

TEST(ConfigProblem, DescribesEachBound) {
  const auto range = check_range(Setting::survey_azimuth_min_inclination_deg, 45.0, 0.0, 45.0, Ends::open_high);
  ASSERT_TRUE(range);
  EXPECT_EQ(range->setting, Setting::survey_azimuth_min_inclination_deg);
  EXPECT_EQ(range->bound, Bound::range);
  EXPECT_EQ(range->value, 45.0);
  EXPECT_EQ(describe(*range), "must be in [0, 45)");
  EXPECT_EQ(to_string(*range), "survey.azimuth_min_inclination_deg must be in [0, 45)");
  EXPECT_EQ(describe(*check_range(Setting::still_time_s, 0.0, 0.0, 3600.0, Ends::open_low, "seconds")),
            "must be in (0, 3600] seconds");
  EXPECT_EQ(describe(*check_range(Setting::qc_gravity_reference_g, 3.0, 0.5, 2.0, Ends::open)), "must be in (0.5, 2)");
  EXPECT_EQ(describe(*check_whole_range(Setting::sweep_sectors, 99, 3, 72)), "must be between 3 and 72, got 99");
  EXPECT_EQ(describe(*check_at_least(Setting::fit_max_condition, 0.5, 1.0)), "must be at least 1");
  EXPECT_EQ(describe(*check_positive(Setting::max_fit_residual_rms_deg, 0.0)), "must be positive");
  EXPECT_EQ(describe(*check_positive_number(Setting::vector_max_bias_sigma_nt, kInf)), "must be a positive number");
  EXPECT_EQ(describe(*check_finite(Setting::reference_azimuth_deg, kNaN)), "must be a finite number");
  EXPECT_FALSE(check_positive_number(Setting::vector_max_bias_sigma_nt, 1.0));
  EXPECT_FALSE(check_finite(Setting::reference_azimuth_deg, -720.0));
}

TEST(ConfigProblem, ThrowIfThrowsTheWordsOfTheProblem) {
  EXPECT_NO_THROW(throw_if(std::nullopt));
  try {
    throw_if(check_whole_range(Setting::sweep_sectors, 2, 3, 72));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "sweep.sectors must be between 3 and 72, got 2");
  }
}

// ---- ProcessorConfig::check(): the setting named for each bad value ----------

struct Bad {
  const char* what;
  std::function<void(ProcessorConfig&)> make_bad;
  Setting setting;
  Bound bound;
};

ProcessorConfig with_field() {
  ProcessorConfig c;
  c.reference_field = EarthField{50000.0, 60.0};
  return c;
}

TEST(ProcessorConfigCheck, DefaultsAreValid) {
  EXPECT_FALSE(ProcessorConfig{}.check());
  EXPECT_FALSE(with_field().check());
  ProcessorConfig vector = with_field();
  vector.reference_mode = ReferenceMode::vector;
  EXPECT_FALSE(vector.check());
}

TEST(ProcessorConfigCheck, NamesTheSettingAndTheBound) {
  const Bad bad[] = {
      {"sweep.sectors 2", [](ProcessorConfig& c) { c.sweep.sectors = 2; }, Setting::sweep_sectors, Bound::whole_range},
      {"sweep.order 7", [](ProcessorConfig& c) { c.sweep.order = 7; }, Setting::sweep_order, Bound::whole_range},
      {"order 3 on 6 sectors", [](ProcessorConfig& c) { c.sweep.sectors = 6; }, Setting::sweep_order,
       Bound::enough_sectors},
      {"min samples 0", [](ProcessorConfig& c) { c.sweep.min_samples_per_sector = 0; },
       Setting::sweep_min_samples_per_sector, Bound::at_least},
      {"sweep inclination tolerance 0", [](ProcessorConfig& c) { c.sweep.inclination_tolerance_deg = 0.0; },
       Setting::sweep_inclination_tolerance_deg, Bound::range},
      {"sweep gravity tolerance NaN", [](ProcessorConfig& c) { c.sweep.gravity_tolerance = kNaN; },
       Setting::sweep_gravity_tolerance, Bound::range},
      {"sweep duration 1e6", [](ProcessorConfig& c) { c.sweep.max_duration_s = 1e6; }, Setting::sweep_max_duration_s,
       Bound::range},
      {"station inclination 0", [](ProcessorConfig& c) { c.station.inclination_deg = 0.0; },
       Setting::station_inclination_deg, Bound::range},
      {"station azimuth 181", [](ProcessorConfig& c) { c.station.azimuth_deg = 181.0; }, Setting::station_azimuth_deg,
       Bound::range},
      {"hysteresis 1", [](ProcessorConfig& c) { c.station.hysteresis = 1.0; }, Setting::station_hysteresis,
       Bound::range},
      {"window 0", [](ProcessorConfig& c) { c.station.window_frames = 0; }, Setting::station_window_frames,
       Bound::range},
      {"azimuth min inclination 45", [](ProcessorConfig& c) { c.survey.azimuth_min_inclination_deg = 45.0; },
       Setting::survey_azimuth_min_inclination_deg, Bound::range},
      {"toolface min inclination -1", [](ProcessorConfig& c) { c.survey.gravity_toolface_min_inclination_deg = -1.0; },
       Setting::survey_gravity_toolface_min_inclination_deg, Bound::range},
      {"max condition 0.5", [](ProcessorConfig& c) { c.fit_limits.max_condition = 0.5; }, Setting::fit_max_condition,
       Bound::at_least},
      {"max residual 0", [](ProcessorConfig& c) { c.max_fit_residual_rms_deg = 0.0; },
       Setting::max_fit_residual_rms_deg, Bound::positive},
      {"reference azimuth NaN", [](ProcessorConfig& c) { c.reference_azimuth_deg = kNaN; },
       Setting::reference_azimuth_deg, Bound::finite},
      {"declination 181", [](ProcessorConfig& c) { c.north.declination_deg = 181.0; }, Setting::north_declination_deg,
       Bound::range},
      {"convergence NaN", [](ProcessorConfig& c) { c.north.grid_convergence_deg = kNaN; },
       Setting::north_grid_convergence_deg, Bound::range},
      {"qc gravity reference 2", [](ProcessorConfig& c) { c.qc.gravity_reference_g = 2.0; },
       Setting::qc_gravity_reference_g, Bound::range},
      {"qc gravity tolerance 0", [](ProcessorConfig& c) { c.qc.gravity_tolerance_g = 0.0; },
       Setting::qc_gravity_tolerance_g, Bound::range},
      {"qc field tolerance 1e5", [](ProcessorConfig& c) { c.qc.field_tolerance_nt = 1e5; },
       Setting::qc_field_tolerance_nt, Bound::range},
      {"qc dip tolerance 90", [](ProcessorConfig& c) { c.qc.dip_tolerance_deg = 90.0; }, Setting::qc_dip_tolerance_deg,
       Bound::range},
      {"field total 0",
       [](ProcessorConfig& c) {
         c.reference_field = EarthField{0.0, 60.0};
       },
       Setting::reference_field_total, Bound::positive_number},
      {"field dip 90",
       [](ProcessorConfig& c) {
         c.reference_field = EarthField{50000.0, 90.0};
       },
       Setting::reference_field_dip_deg, Bound::range},
      {"vector stations 21", [](ProcessorConfig& c) { c.vector.max_stations = 21; }, Setting::vector_max_stations,
       Bound::range},
      {"vector same inclination 0", [](ProcessorConfig& c) { c.vector.same_station_inclination_deg = 0.0; },
       Setting::vector_same_station_inclination_deg, Bound::range},
      {"vector same azimuth 91", [](ProcessorConfig& c) { c.vector.same_station_azimuth_deg = 91.0; },
       Setting::vector_same_station_azimuth_deg, Bound::range},
      {"vector frames 0", [](ProcessorConfig& c) { c.vector.frames_per_sector = 0; }, Setting::vector_frames_per_sector,
       Bound::range},
      {"bias sigma inf", [](ProcessorConfig& c) { c.vector.limits.max_bias_sigma_nt = kInf; },
       Setting::vector_max_bias_sigma_nt, Bound::positive_number},
      {"azimuth sigma 0", [](ProcessorConfig& c) { c.vector.limits.max_azimuth_sigma_deg = 0.0; },
       Setting::vector_max_azimuth_sigma_deg, Bound::positive_number},
      {"still time 0", [](ProcessorConfig& c) { c.still.still_time_s = 0.0; }, Setting::still_time_s, Bound::range},
      {"still toolface 180", [](ProcessorConfig& c) { c.still.max_toolface_change_deg = 180.0; },
       Setting::still_max_toolface_change_deg, Bound::range},
      {"still gravity 3 (mg as g)", [](ProcessorConfig& c) { c.still.gravity_tolerance_g = 3.0; },
       Setting::still_gravity_tolerance_g, Bound::range},
      {"still axis change NaN", [](ProcessorConfig& c) { c.still.max_gravity_axis_change_g = kNaN; },
       Setting::still_max_gravity_axis_change_g, Bound::range},
      {"command window 11", [](ProcessorConfig& c) { c.still.command_window_s = 11.0; },
       Setting::still_command_window_s, Bound::range},
      {"frame rate 0", [](ProcessorConfig& c) { c.max_frame_rate_hz = 0.0; }, Setting::max_frame_rate_hz, Bound::range},
  };
  for (const Bad& b : bad) {
    ProcessorConfig c = with_field();
    b.make_bad(c);
    const auto problem = c.check();
    ASSERT_TRUE(problem) << b.what;
    EXPECT_EQ(problem->setting, b.setting) << b.what << ": " << to_string(*problem);
    EXPECT_EQ(problem->bound, b.bound) << b.what << ": " << to_string(*problem);
    try {
      c.validate();
      ADD_FAILURE() << b.what << ": validate() accepted it";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(e.what(), to_string(*problem)) << b.what;
    }
    EXPECT_THROW(FrameProcessor{c}, std::invalid_argument) << b.what;
  }
}

TEST(ProcessorConfigCheck, SettingsOfWhatIsOffAreNotChecked) {
  ProcessorConfig c;  // no reference field: the field and vector settings do not matter
  c.vector.max_stations = 0;
  c.reference_field.reset();
  EXPECT_FALSE(c.check());
  c = with_field();
  c.vector_enabled = false;
  c.vector.frames_per_sector = 0;
  EXPECT_FALSE(c.check());
  c = {};
  c.station_surveys = false;
  c.still.still_time_s = -1.0;
  EXPECT_FALSE(c.check());
}

TEST(ProcessorConfigCheck, TheVectorModeNeedsAFieldAndTheVectorModel) {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::vector;
  ASSERT_TRUE(c.check());
  EXPECT_EQ(c.check()->setting, Setting::reference_mode);
  EXPECT_EQ(c.check()->bound, Bound::needs_reference_field);
  c.reference_field = EarthField{50000.0, 60.0};
  c.vector_enabled = false;
  ASSERT_TRUE(c.check());
  EXPECT_EQ(c.check()->bound, Bound::needs_vector_model);
}

TEST(ProcessorConfigCheck, OrderAndSectorsTogether) {
  ProcessorConfig c;
  c.sweep.sectors = 8;
  c.sweep.order = 4;
  const auto p = c.check();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->setting, Setting::sweep_order);
  EXPECT_EQ(p->bound, Bound::enough_sectors);
  EXPECT_EQ(p->value, 4.0);
  EXPECT_EQ(p->lo, 9.0);
  EXPECT_EQ(p->hi, 8.0);
  EXPECT_EQ(to_string(*p), "sweep.order needs 9 sectors (2N+1) for order 4 but sweep.sectors is 8");
}

}  // namespace
}  // namespace mwd
