#include "geoloc/estimator/geolocation_equation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/estimator/target_geolocation.h"
#include "geoloc_test/eigen_matchers.h"
#include "geoloc_test/numeric_jacobian.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;
using Vec7 = Eigen::Matrix<double, 7, 1>;

Bearing BearingFrom(const Vec7& y1, double yaw) {
  Bearing b;
  b.nav.p_in_nav = y1.head<3>();
  b.xy_image = y1.segment<2>(3);
  b.nav.attitude = {yaw, y1(5), y1(6)};
  return b;
}

class GeolocationEquation : public ::testing::TestWithParam<geometry::CameraMount> {};

TEST_P(GeolocationEquation, ExactBearingMeetsTheGoi) {
  const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(GetParam(), 45.0 * M_PI / 180);
  const Eigen::Vector3d goi(3.0, -2.0, 1.5);
  const test::TruthFrame frame{0.0, {-40.0, -45.0, -45.0}, {0.6, 0.05, -0.03}};
  Eigen::Vector2d xy;
  ASSERT_TRUE(test::Observe(frame, Rbc, goi, M_PI / 2 - 0.01, &xy));
  Bearing b;
  b.nav.p_in_nav = frame.p_in_nav;
  b.nav.attitude = frame.attitude;
  b.xy_image = xy;
  const GeolocationLinearization lin = LinearizeGeolocation(b, Rbc, goi.z(), 0.0);
  ASSERT_EQ(lin.status, Status::kOk) << lin.message;
  EXPECT_THAT(lin.F, IsNear(Eigen::Vector2d(goi.head<2>()), 1e-9));
}

TEST_P(GeolocationEquation, JacobiansMatchFiniteDifferences) {
  const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(GetParam(), 40.0 * M_PI / 180);
  Vec7 y1;
  y1 << 10.0, -5.0, -45.0, 0.05, -0.08, 0.04, -0.06;
  const double yaw = 0.7, goi_down = 2.0;
  const GeolocationLinearization lin =
      LinearizeGeolocation(BearingFrom(y1, yaw), Rbc, goi_down, 0.0);
  ASSERT_EQ(lin.status, Status::kOk);
  const auto A = test::NumericJacobian<2, 7>(
      [&](const Vec7& y) -> Eigen::Vector2d {
        return LinearizeGeolocation(BearingFrom(y, yaw), Rbc, goi_down, 0.0).F;
      },
      y1);
  EXPECT_THAT(lin.A, IsNear(A, 1e-5));
  const auto B = test::NumericJacobian<2, 1>(
      [&](const Eigen::Matrix<double, 1, 1>& psi) -> Eigen::Vector2d {
        return LinearizeGeolocation(BearingFrom(y1, psi(0)), Rbc, goi_down, 0.0).F;
      },
      Eigen::Matrix<double, 1, 1>(yaw));
  EXPECT_THAT(lin.B, IsNear(Eigen::Vector2d(B), 1e-5));
}

TEST_P(GeolocationEquation, YawBiasCorrectionEqualsRemovingItFromTheMeasurement) {
  const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(GetParam(), 45.0 * M_PI / 180);
  Vec7 y1;
  y1 << 0, 0, -45, 0.1, 0.05, 0.02, 0.01;
  const auto a = LinearizeGeolocation(BearingFrom(y1, 0.9), Rbc, 0.0, 0.3);
  const auto b = LinearizeGeolocation(BearingFrom(y1, 0.6), Rbc, 0.0, 0.0);
  EXPECT_THAT(a.F, IsNear(b.F, 1e-12));
  EXPECT_THAT(a.B, IsNear(b.B, 1e-12));
}

INSTANTIATE_TEST_SUITE_P(Mounts, GeolocationEquation,
                         ::testing::Values(geometry::CameraMount::kForward,
                                           geometry::CameraMount::kSide));

TEST(GeolocationEquationSingular, NadirViewHasFiniteJacobians) {
  // Straight down: the range is zero and B_k (dF/dpsi) vanishes at the centre.
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 2);
  Vec7 y1;
  y1 << 5, 6, -45, 0, 0, 0, 0;
  const auto lin = LinearizeGeolocation(BearingFrom(y1, 0.4), Rbc, 0.0, 0.0);
  ASSERT_EQ(lin.status, Status::kOk);
  EXPECT_THAT(lin.F, IsNear(Eigen::Vector2d(5, 6), 1e-12));
  EXPECT_THAT(lin.B, IsNear(Eigen::Vector2d::Zero(), 1e-12));
  EXPECT_TRUE(lin.A.allFinite());
}

TEST(GeolocationEquationSingular, RayAboveTheHorizonIsAnError) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, 0.0);  // level axis
  Vec7 y1;
  y1 << 0, 0, -45, 0, -0.2, 0, 0;  // image y < 0: above the axis, above the horizon
  const auto lin = LinearizeGeolocation(BearingFrom(y1, 0.0), Rbc, 0.0, 0.0);
  EXPECT_EQ(lin.status, Status::kRayAboveHorizon);
  EXPECT_NE(lin.message.find("below the horizon"), std::string::npos);
  EXPECT_TRUE(lin.F.allFinite());
}

TEST(GeolocationEquationSingular, GrazingRayIsAnError) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, 0.0);
  Vec7 y1;
  y1 << 0, 0, -45, 0, 1e-5, 0, 0;  // 0.0006 deg below the horizon
  EXPECT_EQ(LinearizeGeolocation(BearingFrom(y1, 0.0), Rbc, 0.0, 0.0).status,
            Status::kRayAboveHorizon);
}

// Every eq (1) entry point checks its options: a threshold that is NaN or
// not in (0, pi/2) is kInvalidInput in the options' words, not a ray error.
TEST(GeolocationEquationOptions, CheckedAtEveryEntryPoint) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  Vec7 y1;
  y1 << 0, 0, -45, 0, 0, 0, 0;  // 45 deg below the horizon: a good ray
  const Bearing b = BearingFrom(y1, 0.0);
  GoiCalibration cal;
  cal.reference_down_m = -45.0;
  cal.h_m = -45.0;
  ASSERT_EQ(LinearizeGeolocation(b, Rbc, 0.0, 0.0).status, Status::kOk);
  for (double bad : {0.0, -0.1, M_PI / 2, std::nan("")}) {
    GeolocationEquationOptions o;
    o.min_ray_depression_rad = bad;
    const GeolocationLinearization lin = LinearizeGeolocation(b, Rbc, 0.0, 0.0, o);
    EXPECT_EQ(lin.status, Status::kInvalidInput) << bad;
    EXPECT_NE(lin.message.find("GeolocationEquationOptions.min_ray_depression_rad"),
              std::string::npos)
        << lin.message;
    const TargetFix shot = LocateTargetSingleShot(b, Rbc, cal, o);
    EXPECT_EQ(shot.status, Status::kInvalidInput) << bad;
    EXPECT_NE(shot.message.find("GeolocationEquationOptions"), std::string::npos) << shot.message;
    EXPECT_EQ(LocateTargetUsualApproach(b, Rbc, 0.0, o).status, Status::kInvalidInput) << bad;
  }
}

}  // namespace
}  // namespace geoloc::estimator
