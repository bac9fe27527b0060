#include "geoloc/geometry/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "geoloc_test/eigen_matchers.h"
#include "geoloc_test/numeric_jacobian.h"

namespace geoloc::geometry {
namespace {

using test::IsNear;

TEST(Rotation, YawOnlyTurnsNorthTowardsEast) {
  // Yaw 90 deg: body x (forward) points east in NED.
  const Eigen::Matrix3d R = RotationNavFromBody({M_PI / 2, 0, 0});
  EXPECT_THAT(Eigen::Vector3d(R * Eigen::Vector3d::UnitX()),
              IsNear(Eigen::Vector3d::UnitY(), 1e-15));
}

TEST(Rotation, PitchUpRaisesTheNose) {
  const Eigen::Matrix3d R = RotationNavFromBody({0, 0.3, 0});
  const Eigen::Vector3d nose = R * Eigen::Vector3d::UnitX();
  EXPECT_LT(nose.z(), 0.0);  // NED: up is negative down
}

TEST(Rotation, IsOrthonormal) {
  const Eigen::Matrix3d R = RotationNavFromBody({1.1, -0.4, 0.7});
  EXPECT_THAT(Eigen::Matrix3d(R * R.transpose()), IsNear(Eigen::Matrix3d::Identity(), 1e-14));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
}

TEST(Rotation, DerivativesMatchFiniteDifferences) {
  const Attitude a{0.8, -0.2, 0.35};
  const RotationNavFromBodyDerivatives d = RotationNavFromBodyWithDerivatives(a);
  const double h = 1e-6;
  auto fd = [&](int which) {
    Attitude p = a, m = a;
    double* pp[] = {&p.yaw_rad, &p.pitch_rad, &p.roll_rad};
    double* mm[] = {&m.yaw_rad, &m.pitch_rad, &m.roll_rad};
    *pp[which] += h;
    *mm[which] -= h;
    return Eigen::Matrix3d((RotationNavFromBody(p) - RotationNavFromBody(m)) / (2 * h));
  };
  EXPECT_THAT(d.d_yaw, IsNear(fd(0), 1e-9));
  EXPECT_THAT(d.d_pitch, IsNear(fd(1), 1e-9));
  EXPECT_THAT(d.d_roll, IsNear(fd(2), 1e-9));
  EXPECT_THAT(d.R, IsNear(RotationNavFromBody(a), 0.0));
}

TEST(CameraMount, ForwardAxisIsDepressedAlongBodyX) {
  const double beta = 45.0 * M_PI / 180;
  const Eigen::Matrix3d R = RotationBodyFromCamera(CameraMount::kForward, beta);
  EXPECT_THAT(Eigen::Vector3d(R.col(2)),
              IsNear(Eigen::Vector3d(std::cos(beta), 0, std::sin(beta)), 1e-15));
  EXPECT_THAT(Eigen::Vector3d(R.col(0)), IsNear(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(CameraMount, SideAxisLooksStarboardAndDown) {
  const double beta = 45.0 * M_PI / 180;
  const Eigen::Matrix3d R = RotationBodyFromCamera(CameraMount::kSide, beta);
  EXPECT_THAT(Eigen::Vector3d(R.col(2)),
              IsNear(Eigen::Vector3d(0, std::cos(beta), std::sin(beta)), 1e-15));
  EXPECT_GT(R.col(1).z(), 0.0);  // image y points down-ish
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(CameraMount, NadirIsStraightDown) {
  const Eigen::Matrix3d R = RotationBodyFromCamera(CameraMount::kForward, M_PI / 2);
  EXPECT_THAT(Eigen::Vector3d(R.col(2)), IsNear(Eigen::Vector3d::UnitZ(), 1e-15));
  // Image up (-y) points forward.
  EXPECT_THAT(Eigen::Vector3d(-R.col(1)), IsNear(Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 0.0);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * M_PI, 1e-12);
}

}  // namespace
}  // namespace geoloc::geometry
