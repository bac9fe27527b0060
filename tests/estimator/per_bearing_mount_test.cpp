// A mount per bearing (Bearing::R_body_from_camera, a gimbal's reported
// angles): a bearing that carries the fixed mount gives the bits of the
// fixed-mount call, in every estimator, whatever the argument; and bearings
// whose mounts change frame to frame recover the noise-free truth through
// their own mounts (eq (1) with R_body_from_camera(k)).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/cramer_rao.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/estimator/target_geolocation.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

const double kBias = 30.0 * M_PI / 180;

Eigen::Matrix3d SideMount() {
  return geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
}

// A mount no bearing should take: 90 deg off and looking up.
Eigen::Matrix3d WrongMount() {
  return geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, -M_PI / 3);
}

std::vector<Bearing> Carrying(std::vector<Bearing> bearings, const Eigen::Matrix3d& R) {
  for (Bearing& b : bearings) b.R_body_from_camera = R;
  return bearings;
}

TEST(PerBearingMount, TheFixedMountCarriedByEachBearingGivesTheSameBits) {
  const Eigen::Matrix3d R = SideMount();
  const Eigen::Vector3d goi(5, -3, 2);
  const auto fixed = test::ExactBearings(test::LoiterFrames(), R, goi, kBias);
  const auto carried = Carrying(fixed, R);
  const MeasurementNoise noise = test::PaperNoise();

  const CalibrationResult a = CalibrateLoiter(fixed, R, noise, {});
  const CalibrationResult b = CalibrateLoiter(carried, WrongMount(), noise, {});
  ASSERT_EQ(a.status, Status::kOk) << a.message;
  EXPECT_EQ(a.calibration.yaw_bias_rad, b.calibration.yaw_bias_rad);
  EXPECT_EQ(a.calibration.h_m, b.calibration.h_m);
  EXPECT_EQ(a.calibration.goi_ne_m, b.calibration.goi_ne_m);

  const JointEstimate ja = CalibrateJointLoiter(fixed, R, noise);
  const JointEstimate jb = CalibrateJointLoiter(carried, WrongMount(), noise);
  ASSERT_EQ(ja.status, Status::kOk) << ja.message;
  EXPECT_EQ(ja.goi_in_nav, jb.goi_in_nav);
  EXPECT_EQ(ja.calibration.yaw_bias_rad, jb.calibration.yaw_bias_rad);
  EXPECT_EQ(ja.covariance, jb.covariance);

  const TargetFix sa = LocateTargetSingleShot(fixed[10], R, ja.calibration);
  const TargetFix sb = LocateTargetSingleShot(carried[10], WrongMount(), ja.calibration);
  ASSERT_EQ(sa.status, Status::kOk) << sa.message;
  EXPECT_EQ(sa.p_in_nav, sb.p_in_nav);

  const FusedTarget fa = FuseTarget(fixed, R, noise, ja.calibration, Eigen::Matrix2d::Zero());
  const FusedTarget fb =
      FuseTarget(carried, WrongMount(), noise, ja.calibration, Eigen::Matrix2d::Zero());
  ASSERT_EQ(fa.status, Status::kOk) << fa.message;
  EXPECT_EQ(fa.p_in_nav, fb.p_in_nav);

  std::vector<CrlbFrame> frames;
  for (const Bearing& x : fixed) {
    CrlbFrame c;
    c.true_nav = x.nav;
    c.true_nav.attitude.yaw_rad -= kBias;
    c.points_seen = {0};
    frames.push_back(c);
  }
  CrlbPoint g;
  g.p_in_nav = goi;
  const CramerRaoBound ca = ComputeCramerRaoBound(frames, {g}, R, noise);
  for (CrlbFrame& c : frames) c.R_body_from_camera = R;
  const CramerRaoBound cb = ComputeCramerRaoBound(frames, {g}, WrongMount(), noise);
  ASSERT_EQ(ca.status, Status::kOk) << ca.message;
  EXPECT_EQ(ca.covariance, cb.covariance);
}

TEST(PerBearingMount, MovingMountsRecoverTheNoiseFreeTruth) {
  // A side camera whose azimuth and depression swing by +-15 and +-10 deg
  // over the loiter; each bearing is made through, and carries, its own.
  const Eigen::Vector3d goi(5, -3, 2);
  const auto frames = test::LoiterFrames();
  std::vector<Bearing> bearings;
  for (size_t k = 0; k < frames.size(); ++k) {
    const double az = M_PI / 2 + 0.26 * std::sin(0.21 * k);
    const double dep = M_PI / 4 + 0.17 * std::cos(0.13 * k);
    Eigen::Matrix3d Rz;
    Rz << std::cos(az), -std::sin(az), 0, std::sin(az), std::cos(az), 0, 0, 0, 1;
    const Eigen::Matrix3d R =
        Rz * geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, dep);
    auto one = test::ExactBearings({frames[k]}, R, goi, kBias, M_PI / 4);
    for (Bearing& b : one) b.R_body_from_camera = R;
    bearings.insert(bearings.end(), one.begin(), one.end());
  }
  ASSERT_GT(bearings.size(), 50u);
  LoiterCalibrationOptions o;
  o.wls.linearization = WlsLinearization::kIterated;
  o.tolerance_rad = 1e-12;
  const CalibrationResult r = CalibrateLoiter(bearings, WrongMount(), test::PaperNoise(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -47.0, 47.0 * 1e-6);
  EXPECT_NEAR((r.calibration.goi_ne_m - goi.head<2>()).norm(), 0.0, 1e-6);

  const MeasurementNoise zero{0, 0, 0, 0, 0, 0, 0, 0};
  const JointEstimate j = CalibrateJointLoiter(bearings, WrongMount(), zero);
  ASSERT_EQ(j.status, Status::kOk) << j.message;
  EXPECT_NEAR(j.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR((j.goi_in_nav - goi).norm(), 0.0, 47.0 * 1e-6);

  // The same bearings read through one nominal mount miss the truth: the
  // per-bearing mount is what recovers it.
  std::vector<Bearing> nominal = bearings;
  for (Bearing& b : nominal) b.R_body_from_camera.reset();
  const CalibrationResult wrong = CalibrateLoiter(nominal, SideMount(), test::PaperNoise(), o);
  if (wrong.status == Status::kOk) {
    EXPECT_GT(std::abs(wrong.calibration.yaw_bias_rad - kBias) +
                  (wrong.calibration.goi_ne_m - goi.head<2>()).norm(),
              1e-2);
  }
}

}  // namespace
}  // namespace geoloc::estimator
