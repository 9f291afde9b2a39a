#include "brdfkit/montecarlo/special.hpp"

#include <gtest/gtest.h>

namespace {

using namespace brdfkit::montecarlo;

TEST(Special, ChiSquarePValuesMatchTables) {
  EXPECT_NEAR(chi2_p_value(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_p_value(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(chi2_p_value(1118.9481, 1000), 0.005, 2e-5);
  EXPECT_NEAR(gamma_p(2.5, 1.0) + gamma_q(2.5, 1.0), 1.0, 1e-15);
}

TEST(Special, StudentAndNormalQuantiles) {
  EXPECT_NEAR(student_t_quantile(0.975, 15), 2.131450, 1e-5);
  EXPECT_NEAR(student_t_quantile(0.995, 10), 3.169273, 1e-5);
  EXPECT_NEAR(normal_quantile(0.975), 1.959964, 1e-6);
}

TEST(Special, SidakMatchesPbrtsCorrection) {
  EXPECT_NEAR(sidak(0.01, 5), 0.00201, 1e-5);
  EXPECT_DOUBLE_EQ(sidak(0.01, 1), 0.01);
}

}  // namespace
