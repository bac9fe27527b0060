#include "geoloc/estimator/calibration.h"

#include <gtest/gtest.h>

#include "geoloc/estimator/target_geolocation.h"
#include "geoloc_test/eigen_matchers.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;
const double kBias = 30.0 * M_PI / 180;

TEST(OverflightCalibration, IteratedRecoversNoiseFreeTruth) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  OverflightCalibrationOptions o;
  o.wls.linearization = WlsLinearization::kIterated;
  const CalibrationResult r = CalibrateOverflight(bearings, Rbc, test::PaperNoise(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -45.0, 45.0 * 1e-6);
  EXPECT_NEAR(r.calibration.goi_down_m(), 0.0, 1e-6);
}

TEST(LoiterCalibration, IteratedFixedPointRecoversNoiseFreeTruth) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  LoiterCalibrationOptions o;
  o.wls.linearization = WlsLinearization::kIterated;
  o.tolerance_rad = 1e-12;
  const CalibrationResult r = CalibrateLoiter(bearings, Rbc, test::PaperNoise(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -45.0, 45.0 * 1e-6);
  EXPECT_THAT(r.calibration.goi_ne_m, IsNear(Eigen::Vector2d::Zero(), 1e-6));
  EXPECT_EQ(r.yaw_bias_trace_rad.front(), 0.0);  // delta psi_0 = 0, as the paper
  EXPECT_EQ(static_cast<int>(r.yaw_bias_trace_rad.size()), r.iterations + 1);
}

TEST(LoiterCalibration, PaperFixedPointConvergesFastToItsOwnFixedPoint) {
  // Table III shape: from delta psi_0 = 0 the iterate is within 0.05 deg of
  // its limit after at most 6 steps.
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  LoiterCalibrationOptions o;
  o.tolerance_rad = 1e-10;
  const CalibrationResult r = CalibrateLoiter(bearings, Rbc, test::PaperNoise(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const double limit = r.calibration.yaw_bias_rad;
  ASSERT_GE(r.yaw_bias_trace_rad.size(), 7u);
  EXPECT_LT(std::abs(r.yaw_bias_trace_rad[6] - limit), 0.05 * M_PI / 180);
  // The single linearisation's own limit is biased, but near the truth.
  EXPECT_LT(std::abs(limit - kBias), 5.0 * M_PI / 180);
}

TEST(LoiterCalibration, IterationCapIsReported) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  LoiterCalibrationOptions o;
  o.max_iterations = 1;
  o.tolerance_rad = 1e-12;
  const CalibrationResult r = CalibrateLoiter(bearings, Rbc, test::PaperNoise(), o);
  EXPECT_EQ(r.status, Status::kNoConvergence);
  EXPECT_NE(r.message.find("did not converge"), std::string::npos);
}

TEST(TargetGeolocation, SingleShotWithTrueCalibrationIsExact) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const test::TruthFrame frame{0.0, {10.0, 0.0, -45.0}, {0.0, 0.0, 0.0}};
  const Eigen::Vector3d target(58.0, 5.0, 0.0);
  const auto bearings = test::ExactBearings({frame}, Rbc, target, kBias);
  ASSERT_EQ(bearings.size(), 1u);
  GoiCalibration cal;
  cal.yaw_bias_rad = kBias;
  cal.h_m = -45.0;
  cal.reference_down_m = -45.0;
  const TargetFix fix = LocateTargetSingleShot(bearings[0], Rbc, cal);
  ASSERT_EQ(fix.status, Status::kOk) << fix.message;
  EXPECT_THAT(fix.p_in_nav, IsNear(target, 1e-9));
}

TEST(TargetGeolocation, UsualApproachRotatesTheFixAboutTheUavByTheBias) {
  // Level flight: a yaw error turns the ray about the vertical through the
  // UAV, so the ground fix is the truth rotated by delta psi about the UAV.
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const test::TruthFrame frame{0.0, {10.0, 0.0, -45.0}, {0.0, 0.0, 0.0}};
  const Eigen::Vector3d target(58.0, 5.0, 0.0);
  const auto bearings = test::ExactBearings({frame}, Rbc, target, kBias);
  const TargetFix fix = LocateTargetUsualApproach(bearings[0], Rbc, target.z());
  ASSERT_EQ(fix.status, Status::kOk);
  const Eigen::Vector2d rel = target.head<2>() - frame.p_in_nav.head<2>();
  const Eigen::Vector2d rotated(std::cos(kBias) * rel.x() - std::sin(kBias) * rel.y(),
                                std::sin(kBias) * rel.x() + std::cos(kBias) * rel.y());
  EXPECT_THAT(Eigen::Vector2d(fix.p_in_nav.head<2>()),
              IsNear(Eigen::Vector2d(frame.p_in_nav.head<2>() + rotated), 1e-9));
}

TEST(TargetGeolocation, RayAboveTheHorizonIsAnError) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, 0.0);
  Bearing b;
  b.nav.p_in_nav = {0, 0, -45};
  b.xy_image = {0.0, -0.3};
  GoiCalibration cal;
  cal.h_m = -45;
  const TargetFix fix = LocateTargetSingleShot(b, Rbc, cal);
  EXPECT_EQ(fix.status, Status::kRayAboveHorizon);
  EXPECT_TRUE(fix.p_in_nav.allFinite());
}

}  // namespace
}  // namespace geoloc::estimator
