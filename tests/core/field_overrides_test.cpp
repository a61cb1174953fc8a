#include "core/field_overrides.hpp"

#include <gtest/gtest.h>

namespace {

mwd::GeomagneticField modelled() {
  mwd::GeomagneticField f;
  f.total_nt = 50000.0;
  f.inclination_deg = 70.0;
  f.declination_deg = -2.0;
  return f;
}

TEST(FieldOverrides, NoneConfiguredGivesTheModel) {
  const auto r = mwd::apply_field_overrides(modelled(), {});
  EXPECT_EQ(r.total_nt, 50000.0);
  EXPECT_EQ(r.dip_deg, 70.0);
  EXPECT_EQ(r.declination_deg, -2.0);
  EXPECT_EQ(r.total_source, mwd::FieldValueSource::model);
  EXPECT_EQ(r.dip_source, mwd::FieldValueSource::model);
  EXPECT_EQ(r.declination_source, mwd::FieldValueSource::model);
}

TEST(FieldOverrides, ConfiguredValuesTakePrecedenceOneByOne) {
  mwd::FieldOverrides ifr;
  ifr.declination_deg = -1.25;
  auto r = mwd::apply_field_overrides(modelled(), ifr);
  EXPECT_EQ(r.declination_deg, -1.25);
  EXPECT_EQ(r.declination_source, mwd::FieldValueSource::configured);
  EXPECT_EQ(r.total_nt, 50000.0);
  EXPECT_EQ(r.total_source, mwd::FieldValueSource::model);

  ifr.total_nt = 50123.0;
  ifr.dip_deg = 0.0;  // zero is a value, not "unset"
  r = mwd::apply_field_overrides(modelled(), ifr);
  EXPECT_EQ(r.total_nt, 50123.0);
  EXPECT_EQ(r.dip_deg, 0.0);
  EXPECT_EQ(r.total_source, mwd::FieldValueSource::configured);
  EXPECT_EQ(r.dip_source, mwd::FieldValueSource::configured);
  EXPECT_STREQ(mwd::to_string(r.dip_source), "configured");
  EXPECT_STREQ(mwd::to_string(mwd::FieldValueSource::model), "model");
}

}  // namespace
