#include "geoloc/estimator/target_fusion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/estimator/joint_estimator.h"
#include "geoloc_test/eigen_matchers.h"
#include "noisy_bearings.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;
const double kBias = 30.0 * M_PI / 180;

Eigen::Matrix3d Camera() {
  return geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
}

GoiCalibration TrueCalibration() {
  GoiCalibration c;
  c.yaw_bias_rad = kBias;
  c.reference_down_m = -45.0;
  c.h_m = -45.0;
  return c;
}

TEST(TargetFusion, RecoversNoiseFreeTarget) {
  const Eigen::Vector3d target(30.0, 8.0, 0.0);
  const auto bearings = test::ExactBearings(test::OverflightFrames(), Camera(), target, kBias);
  ASSERT_GE(bearings.size(), 5u);
  for (TargetAltitudeMode mode : {TargetAltitudeMode::kGoiPlane, TargetAltitudeMode::kFree}) {
    TargetFusionOptions o;
    o.altitude = mode;
    const FusedTarget f = FuseTarget(bearings, Camera(), test::PaperNoise(), TrueCalibration(),
                                     Eigen::Matrix2d::Zero(), o);
    ASSERT_EQ(f.status, Status::kOk) << f.message;
    EXPECT_THAT(f.p_in_nav, IsNear(target, 1e-6 * target.norm())) << TargetAltitudeModeName(mode);
    EXPECT_EQ(f.bearings_used, static_cast<int>(bearings.size()));
    EXPECT_EQ(f.outliers, 0);
  }
}

TEST(TargetFusion, ReportsFailures) {
  const auto bearings =
      test::ExactBearings(test::OverflightFrames(), Camera(), Eigen::Vector3d(30, 8, 0), kBias);
  TargetFusionOptions o;
  o.altitude = TargetAltitudeMode::kFree;
  const std::vector<Bearing> one(bearings.begin(), bearings.begin() + 1);
  const FusedTarget f =
      FuseTarget(one, Camera(), test::PaperNoise(), TrueCalibration(), Eigen::Matrix2d::Zero(), o);
  EXPECT_EQ(f.status, Status::kTooFewBearings);
  o.robust_loss_scale = -1.0;
  EXPECT_EQ(FuseTarget(bearings, Camera(), test::PaperNoise(), TrueCalibration(),
                       Eigen::Matrix2d::Zero(), o)
                .status,
            Status::kInvalidInput);
  EXPECT_EQ(FuseTarget({}, Camera(), test::PaperNoise(), TrueCalibration(), Eigen::Matrix2d::Zero())
                .status,
            Status::kTooFewBearings);
}

// A target 3 m above the GOI's plane, fused with a free down: the start
// (single shots on the GOI plane, eq (17)) is off, so Levenberg-Marquardt
// needs several iterations to triangulate it.
TEST(TargetFusionTermination, ConvergedAndCappedSolves) {
  const Eigen::Vector3d target(30.0, 8.0, -3.0);
  const auto bearings = test::ExactBearings(test::OverflightFrames(), Camera(), target, kBias);
  TargetFusionOptions o;
  o.altitude = TargetAltitudeMode::kFree;
  const FusedTarget done = FuseTarget(bearings, Camera(), test::PaperNoise(), TrueCalibration(),
                                      Eigen::Matrix2d::Zero(), o);
  ASSERT_EQ(done.status, Status::kOk) << done.message;
  EXPECT_EQ(done.solver_termination, SolverTermination::kConvergence);
  EXPECT_GT(done.solver_iterations, 1);
  EXPECT_THAT(done.p_in_nav, IsNear(target, 1e-6 * target.norm()));

  o.max_solver_iterations = 1;
  o.weight_updates = 1;
  const FusedTarget capped = FuseTarget(bearings, Camera(), test::PaperNoise(), TrueCalibration(),
                                        Eigen::Matrix2d::Zero(), o);
  EXPECT_EQ(capped.status, Status::kIterationLimit) << capped.message;
  EXPECT_TRUE(HasEstimate(capped.status));
  EXPECT_EQ(capped.solver_termination, SolverTermination::kNoConvergence);
  EXPECT_EQ(capped.solver_iterations, 1);
  EXPECT_NE(capped.message.find("max_solver_iterations = 1"), std::string::npos) << capped.message;
  // The fix is there, moved from the start, with its covariance.
  EXPECT_TRUE(capped.p_in_nav.allFinite());
  EXPECT_GT((capped.p_in_nav - capped.initial_in_nav).norm(), 1e-6);
  EXPECT_GT((capped.p_in_nav - target).norm(), 1e-9);
  EXPECT_TRUE(capped.covariance.allFinite());
  EXPECT_GT(capped.covariance.trace(), 0.0);
}

struct Growth {
  double clean_rms = 0, shifted_rms = 0, gross_rms = 0, gross_plain_rms = 0;
};

// Seeded trials: GOI calibration by the joint estimator, then the target fused
// from all its bearings, clean and with 10% of them shifted.
Growth RunTrials(int trials, double shift_px, double gross_px) {
  const auto frames = test::OverflightFrames();
  const MeasurementNoise noise = test::PaperNoise();
  const Eigen::Vector3d goi = Eigen::Vector3d::Zero(), target(30.0, 8.0, 0.0);
  const double fx = 1910.0;
  Growth g;
  int n = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Random rng(99, static_cast<std::uint64_t>(trial), 0);  // trial `trial`'s own stream
    const auto obs = test::SimulateBearings(frames, Camera(), {goi, target}, kBias, noise, rng);
    const JointEstimate cal = CalibrateJointOverflight(obs.bearings[0], Camera(), noise);
    if (cal.status != Status::kOk) continue;
    Eigen::Matrix2d cal_cov;
    cal_cov << cal.covariance(3, 3), cal.covariance(3, 2), cal.covariance(2, 3),
        cal.covariance(2, 2);
    const std::vector<Bearing>& clean = obs.bearings[1];
    std::vector<Bearing> shifted = clean, gross = clean;
    for (size_t i = 0; i < clean.size(); ++i) {
      if (i % 10 != 3) continue;  // 10% of the detections
      shifted[i].xy_image.x() += shift_px / fx;
      gross[i].xy_image.x() += gross_px / fx;
    }
    TargetFusionOptions plain;
    plain.loss = RobustLoss::kNone;
    const FusedTarget a = FuseTarget(clean, Camera(), noise, cal.calibration, cal_cov);
    const FusedTarget b = FuseTarget(shifted, Camera(), noise, cal.calibration, cal_cov);
    const FusedTarget c = FuseTarget(gross, Camera(), noise, cal.calibration, cal_cov);
    const FusedTarget d = FuseTarget(gross, Camera(), noise, cal.calibration, cal_cov, plain);
    EXPECT_EQ(a.status, Status::kOk) << a.message;
    if (a.status != Status::kOk || b.status != Status::kOk || c.status != Status::kOk ||
        d.status != Status::kOk) {
      continue;
    }
    ++n;
    g.clean_rms += (a.p_in_nav - target).head<2>().squaredNorm();
    g.shifted_rms += (b.p_in_nav - target).head<2>().squaredNorm();
    g.gross_rms += (c.p_in_nav - target).head<2>().squaredNorm();
    g.gross_plain_rms += (d.p_in_nav - target).head<2>().squaredNorm();
  }
  EXPECT_GT(n, trials * 9 / 10);
  for (double* v : {&g.clean_rms, &g.shifted_rms, &g.gross_rms, &g.gross_plain_rms}) {
    *v = std::sqrt(*v / std::max(n, 1));
  }
  return g;
}

TEST(TargetFusion, ShiftedDetectionsBarelyMoveTheRobustFix) {
  const Growth g = RunTrials(60, 20.0, 600.0);
  std::printf(
      "fused target horizontal rms: clean %.3f m, 10%% shifted 20 px %.3f m (growth %.2f%%), "
      "10%% shifted 600 px %.3f m robust vs %.3f m least squares\n",
      g.clean_rms, g.shifted_rms, 100.0 * (g.shifted_rms / g.clean_rms - 1.0), g.gross_rms,
      g.gross_plain_rms);
  EXPECT_LT(g.shifted_rms, 1.2 * g.clean_rms);
  EXPECT_LT(g.gross_rms, 1.2 * g.clean_rms);
  EXPECT_LT(g.gross_rms, g.gross_plain_rms);
}

}  // namespace
}  // namespace geoloc::estimator
