#include "geoloc/estimator/consistency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geoloc/random/random.h"

namespace geoloc::estimator {
namespace {

TEST(Consistency, NormalQuantileMatchesKnownValues) {
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.025), -1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167813, 1e-11);
  EXPECT_NEAR(NormalQuantile(0.9999), 3.719016485455709, 1e-10);
  EXPECT_TRUE(std::isinf(NormalQuantile(0.0)));
  EXPECT_TRUE(std::isinf(NormalQuantile(1.0)));
}

TEST(Consistency, WilsonHilfertyMatchesChiSquareTables) {
  // Abramowitz & Stegun Table 26.8 / NIST values.
  struct Row {
    double p, k, chi2;
  };
  const Row rows[] = {{0.975, 10, 20.4832}, {0.025, 10, 3.24697},  {0.95, 30, 43.7730},
                      {0.05, 30, 18.4927},  {0.975, 100, 129.561}, {0.025, 100, 74.2219},
                      {0.995, 50, 79.4900}, {0.975, 4, 11.1433}};
  for (const Row& r : rows) {
    const double tol = r.k >= 30 ? 1e-3 : 1e-2;
    EXPECT_NEAR(ChiSquareQuantile(r.p, r.k) / r.chi2, 1.0, tol) << "p " << r.p << " k " << r.k;
  }
}

TEST(Consistency, NeesOfKnownErrors) {
  Eigen::Matrix2d P;
  P << 4.0, 0.0, 0.0, 9.0;
  EXPECT_NEAR(Nees(Eigen::Vector2d(2.0, 3.0), P), 2.0, 1e-12);
  Eigen::Matrix2d bad;
  bad << 1.0, 0.0, 0.0, -1.0;
  EXPECT_TRUE(std::isinf(Nees(Eigen::Vector2d(1.0, 1.0), bad)));
  EXPECT_TRUE(std::isinf(Nees(Eigen::Vector3d(1.0, 1.0, 1.0), P)));
}

TEST(Consistency, BandContainsTheMeanOfTrueChiSquareSamples) {
  const NeesBand b = NeesConsistencyBand(4, 100);
  EXPECT_NEAR(b.lower, ChiSquareQuantile(0.025, 400) / 100, 1e-12);
  EXPECT_LT(b.lower, 4.0);
  EXPECT_GT(b.upper, 4.0);
  Random rng(7, 0, 0);
  const Eigen::Matrix3d P = Eigen::Vector3d(1.0, 4.0, 0.25).asDiagonal();
  std::vector<double> nees;
  for (int i = 0; i < 200; ++i) {
    const double a = rng.Gaussian(), b = rng.Gaussian(), c = rng.Gaussian();  // in this order
    const Eigen::Vector3d e(a, 2.0 * b, 0.5 * c);
    nees.push_back(Nees(e, P));
  }
  const NeesSummary s = SummarizeNees(nees, 3);
  EXPECT_TRUE(s.consistent) << s.mean;
  nees.push_back(Nees(Eigen::Vector3d::Zero(), -P));
  EXPECT_EQ(SummarizeNees(nees, 3).non_finite, 1);
  // An overconfident covariance (half the sigma) is flagged.
  for (double& n : nees) n *= 4.0;
  EXPECT_FALSE(SummarizeNees(nees, 3).consistent);
}

}  // namespace
}  // namespace geoloc::estimator
