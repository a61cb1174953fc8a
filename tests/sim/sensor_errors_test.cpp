// mwd-sim's sensor errors and temperature: a perfect sensor gives exactly the
// counts it always gave; the "typical" errors follow the forward form of
// docs/calibration.md at each temperature; the stand mode holds an attitude.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "core/sensor_model.hpp"
#include "sim/tool_model.hpp"

namespace mwd::sim {
namespace {

ToolModelConfig quiet() {
  ToolModelConfig c;
  c.gravity_noise_g = 0.0;
  c.field_noise_nt = 0.0;
  c.interference = MagneticInterference{};
  c.rpm = 0.0;
  return c;
}

TEST(SimSensorErrors, PerfectSensorsGiveTheCountsTheyAlwaysGave) {
  ToolModelConfig c = scenario("demo");
  ToolModel with(c);
  c.temperature = SimTemperature{25.0, 10.0, 150.0};  // temperature alone changes nothing
  ToolModel ramped(c);
  for (double t = 0.0; t < 20.0; t += 0.37) {
    const SimSample a = with.sample(t), b = ramped.sample(t);
    EXPECT_EQ(a.g, b.g) << t;
    EXPECT_EQ(a.h, b.h) << t;
  }
}

TEST(SimSensorErrors, TypicalErrorsFollowTheForwardFormAtEachTemperature) {
  ToolModelConfig c = quiet();
  apply_sensor_errors("typical", c);
  ToolModel m(c);
  const Attitude a{62.0, 140.0, 215.0};
  for (const double temp : {25.0, 87.5, 150.0}) {
    m.hold(a, temp);
    const SimSample s = m.sample(1.0);
    EXPECT_EQ(s.temperature_c, temp);
    EXPECT_TRUE(s.still);
    const SensorReadings r = ideal_readings(a, c.field, c.interference, c.gravity);
    const double dt = temp - kSimErrorReferenceC;
    for (const auto& [e, v, k, counts] : {std::tuple{c.accelerometer_errors, r.g, c.counts_per_g, s.g},
                                          std::tuple{c.magnetometer_errors, r.h, c.counts_per_nt, s.h}}) {
      const Eigen::Vector3d gain = k * (Eigen::Vector3d::Ones() + e.scale + e.scale_drift * dt);
      const Eigen::Vector3d want = gain.asDiagonal() * (e.misalignment * v) + e.bias + e.bias_drift * dt;
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(counts[static_cast<std::size_t>(i)], want[i], 0.5) << temp;
    }
  }
  // Uncalibrated, the errors are large enough to matter: the perfect tool's counts differ.
  ToolModel perfect(quiet());
  perfect.hold(a, 150.0);
  m.hold(a, 150.0);
  const SimSample p = perfect.sample(1.0), e = m.sample(1.0);
  EXPECT_GT(std::abs(p.g[0] - e.g[0]) + std::abs(p.g[1] - e.g[1]) + std::abs(p.g[2] - e.g[2]), 50);
  EXPECT_THROW(apply_sensor_errors("sloppy", c), std::invalid_argument);
}

TEST(SimTemperature, RampsToItsEndAndHolds) {
  const SimTemperature t{20.0, 6.0, 80.0};  // 6 degC a minute
  EXPECT_DOUBLE_EQ(t.at(0.0), 20.0);
  EXPECT_DOUBLE_EQ(t.at(300.0), 50.0);
  EXPECT_DOUBLE_EQ(t.at(3600.0), 80.0);
  const SimTemperature cooling{150.0, -3.0, 60.0};
  EXPECT_DOUBLE_EQ(cooling.at(3600.0), 60.0);
  ToolModelConfig c;
  c.temperature.start_c = 300.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mwd::sim
