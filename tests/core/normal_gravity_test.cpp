// The WGS 84 normal gravity against its published values.
#include "core/normal_gravity.hpp"

#include <gtest/gtest.h>

namespace mwd {
namespace {

// gamma_e is an input of the formula; gamma_p (the pole) is WGS 84's derived
// constant, which the formula must reproduce.
TEST(NormalGravity, ThePublishedValuesAtTheEquatorAndThePoles) {
  EXPECT_NEAR(normal_gravity_ms2(0.0, 0.0), 9.7803253359, 1e-9);   // gamma_e
  EXPECT_NEAR(normal_gravity_ms2(90.0, 0.0), 9.8321849378, 1e-9);  // gamma_p
  EXPECT_NEAR(normal_gravity_ms2(-90.0, 0.0), 9.8321849378, 1e-9);
}

TEST(NormalGravity, FallsWithHeightByTheFreeAirGradient) {
  // About 3.086e-6 m/s^2 per metre near the surface.
  const double per_metre = (normal_gravity_ms2(57.0, 0.0) - normal_gravity_ms2(57.0, 1000.0)) / 1000.0;
  EXPECT_NEAR(per_metre, 3.086e-6, 0.01e-6);
}

TEST(NormalGravity, InGItIsUpTo0Point3PercentOffOneG) {
  EXPECT_NEAR(normal_gravity_g(0.0, 0.0), 0.99731, 1e-5);
  EXPECT_NEAR(normal_gravity_g(90.0, 0.0), 1.00260, 1e-5);
}

}  // namespace
}  // namespace mwd
