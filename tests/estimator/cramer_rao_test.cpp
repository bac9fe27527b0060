#include "geoloc/estimator/cramer_rao.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "geoloc_test/eigen_matchers.h"
#include "geoloc_test/numeric_jacobian.h"
#include "noisy_bearings.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;

// pi(X, eta) from the conventions directly (synthetic_geometry.h's Observe).
Eigen::Vector2d Project(const Eigen::Vector3d& X, const Eigen::Matrix<double, 6, 1>& pose,
                        const Eigen::Matrix3d& Rbc) {
  const test::TruthFrame f{0.0, pose.head<3>(), {pose(3), pose(4), pose(5)}};
  Eigen::Vector2d xy;
  test::Observe(f, Rbc, X, M_PI / 2 - 1e-3, &xy);
  return xy;
}

// The marginal Fisher information sum_k H_k^T S_k^-1 H_k with numeric
// Jacobians: the Schur-complement form of the bound must equal it.
TEST(CramerRao, SchurFormEqualsTheMarginalInformation) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const Eigen::Vector3d goi(1.0, -2.0, 0.5);
  const auto poses = test::TruePosesSeeing(test::LoiterFrames(), Rbc, goi);
  const MeasurementNoise noise = test::PaperNoise();
  const CramerRaoBound b = ComputeGoiCramerRaoBound(poses, goi, Rbc, noise);
  ASSERT_EQ(b.status, Status::kOk) << b.message;
  Eigen::Matrix<double, 6, 1> var;
  var << 0.36, 0.36, 2.25, std::pow(noise.sigma_yaw_rad, 2), std::pow(noise.sigma_pitch_rad, 2),
      std::pow(noise.sigma_roll_rad, 2);
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  for (const NavMeasurement& nav : poses) {
    Eigen::Matrix<double, 6, 1> eta;
    eta << nav.p_in_nav, nav.attitude.yaw_rad, nav.attitude.pitch_rad, nav.attitude.roll_rad;
    // theta = [X, dpsi]; the measured yaw psi + dpsi enters as psi~ - dpsi.
    const std::function<Eigen::Vector2d(const Eigen::Vector4d&)> of_theta =
        [&](const Eigen::Vector4d& t) {
          Eigen::Matrix<double, 6, 1> e = eta;
          e(3) -= t(3);
          return Project(t.head<3>(), e, Rbc);
        };
    const std::function<Eigen::Vector2d(const Eigen::Matrix<double, 6, 1>&)> of_pose =
        [&](const Eigen::Matrix<double, 6, 1>& e) { return Project(goi, e, Rbc); };
    Eigen::Vector4d t0;
    t0 << goi, 0.0;
    const Eigen::Matrix<double, 2, 4> H = test::NumericJacobian<2, 4>(of_theta, t0);
    const Eigen::Matrix<double, 2, 6> Jp = test::NumericJacobian<2, 6>(of_pose, eta);
    Eigen::Matrix2d S = Jp * var.asDiagonal() * Jp.transpose();
    S.diagonal() += Eigen::Vector2d::Constant(std::pow(noise.sigma_image_x, 2));
    J += H.transpose() * S.inverse() * H;
  }
  // Relative to the scale of each entry's row and column.
  const Eigen::Vector4d scale = J.diagonal().cwiseSqrt();
  const Eigen::Matrix4d rel = (b.information - J).cwiseQuotient(scale * scale.transpose());
  EXPECT_THAT(rel, IsNear(Eigen::Matrix4d::Zero(), 1e-6));
  EXPECT_GT(b.h_sigma_m, 0.0);
  const Eigen::Matrix4d goi_yaw = b.goi_yaw_h_covariance.topLeftCorner<4, 4>();
  EXPECT_THAT(goi_yaw, IsNear(b.covariance, 1e-12));
}

TEST(CramerRao, MoreViewsTightenTheBound) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto poses = test::TruePosesSeeing(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero());
  std::vector<NavMeasurement> half;
  for (size_t i = 0; i < poses.size(); i += 2) half.push_back(poses[i]);
  const MeasurementNoise noise = test::PaperNoise();
  const CramerRaoBound all = ComputeGoiCramerRaoBound(poses, Eigen::Vector3d::Zero(), Rbc, noise);
  const CramerRaoBound some = ComputeGoiCramerRaoBound(half, Eigen::Vector3d::Zero(), Rbc, noise);
  ASSERT_EQ(all.status, Status::kOk);
  ASSERT_EQ(some.status, Status::kOk);
  EXPECT_LT(all.yaw_bias_sigma_rad, some.yaw_bias_sigma_rad);
  EXPECT_LT(all.h_sigma_m, some.h_sigma_m);
}

TEST(CramerRao, TargetWithTiedDownAndFailures) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto frames = test::OverflightFrames();
  const Eigen::Vector3d goi = Eigen::Vector3d::Zero(), target(30.0, 8.0, 0.0);
  std::vector<CrlbFrame> crlb_frames;
  int target_views = 0;
  for (const auto& f : frames) {
    CrlbFrame c;
    c.true_nav.p_in_nav = f.p_in_nav;
    c.true_nav.attitude = f.attitude;
    Eigen::Vector2d xy;
    if (test::Observe(f, Rbc, goi, 15.0 * M_PI / 180, &xy)) c.points_seen.push_back(0);
    if (test::Observe(f, Rbc, target, 15.0 * M_PI / 180, &xy) && target_views < 1) {
      c.points_seen.push_back(1);
      ++target_views;
    }
    crlb_frames.push_back(c);
  }
  CrlbPoint g, t;
  g.p_in_nav = goi;
  t.p_in_nav = target;
  t.down_tied_to_goi = true;
  const MeasurementNoise noise = test::PaperNoise();
  const CramerRaoBound b = ComputeCramerRaoBound(crlb_frames, {g, t}, Rbc, noise);
  ASSERT_EQ(b.status, Status::kOk) << b.message;
  EXPECT_EQ(b.covariance.rows(), 6);  // GOI 3 + target 2 + dpsi
  EXPECT_NEAR(b.point_covariance_ned[1](2, 2), b.point_covariance_ned[0](2, 2), 1e-12);
  // A single view of a free 3-D target does not determine it.
  t.down_tied_to_goi = false;
  EXPECT_EQ(ComputeCramerRaoBound(crlb_frames, {g, t}, Rbc, noise).status,
            Status::kSingularNormalMatrix);
  MeasurementNoise zero = noise;
  zero.sigma_yaw_rad = 0.0;
  EXPECT_EQ(ComputeCramerRaoBound(crlb_frames, {g}, Rbc, zero).status, Status::kInvalidInput);
}

}  // namespace
}  // namespace geoloc::estimator
