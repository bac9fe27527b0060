#include "geoloc/estimator/yaw_bias_wls.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "geoloc_test/eigen_matchers.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;

const double kBias = 30.0 * M_PI / 180;

struct Case {
  const char* name;
  geometry::CameraMount mount;
  std::vector<test::TruthFrame> frames;
};

Case Overflight() {
  return {"overflight", geometry::CameraMount::kForward, test::OverflightFrames()};
}
Case Loiter() { return {"loiter", geometry::CameraMount::kSide, test::LoiterFrames()}; }

class YawBiasWls : public ::testing::TestWithParam<Case> {};

TEST_P(YawBiasWls, IteratedRecoversNoiseFreeTruth) {
  const Case c = GetParam();
  const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(c.mount, M_PI / 4);
  const Eigen::Vector3d goi(0, 0, 0);
  const auto bearings = test::ExactBearings(c.frames, Rbc, goi, kBias);
  ASSERT_GE(bearings.size(), 20u);
  YawBiasWlsOptions o;
  o.linearization = WlsLinearization::kIterated;
  const YawBiasWlsResult r = EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), goi.z(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_EQ(r.linearization, WlsLinearization::kIterated);
  EXPECT_GT(r.iterations, 1);
  EXPECT_NEAR(r.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_THAT(r.goi_ne_m, IsNear(Eigen::Vector2d::Zero(), 1e-6));
  EXPECT_EQ(r.bearings_used, static_cast<int>(bearings.size()));
}

TEST_P(YawBiasWls, PaperSingleLinearisationLeavesASecondOrderBias) {
  // Eq (7) linearises at the measured yaw, delta psi away from the truth, so
  // even noise-free data leave a bias. It is the method's, not a bug: it is
  // the truncation error of eq (7) and shrinks with the cube of the bias
  // (the even-order part is absorbed by the free GOI position gamma_1),
  // which is what we pin here.
  const Case c = GetParam();
  const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(c.mount, M_PI / 4);
  auto residual = [&](double bias) {
    const auto bearings = test::ExactBearings(c.frames, Rbc, Eigen::Vector3d::Zero(), bias);
    const YawBiasWlsResult r =
        EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), 0.0, YawBiasWlsOptions{});
    EXPECT_EQ(r.status, Status::kOk) << r.message;
    EXPECT_EQ(r.iterations, 1);
    return r.yaw_bias_rad - bias;
  };
  const double at30 = residual(kBias);
  const double at2 = residual(2.0 * M_PI / 180), at1 = residual(1.0 * M_PI / 180);
  RecordProperty("residual_bias_deg_at_30deg", std::to_string(at30 * 180 / M_PI));
  EXPECT_GT(std::abs(at30), 0.1 * M_PI / 180) << c.name;  // visible at 30 deg
  EXPECT_LT(std::abs(at30), 0.5 * kBias) << c.name;       // but the step goes the right way
  EXPECT_NEAR(at2 / at1, 8.0, 0.5) << c.name;             // third order
  std::printf("[ residual ] %s: single linearisation at a 30 deg bias leaves %.4f deg\n", c.name,
              at30 * 180 / M_PI);
}

INSTANTIATE_TEST_SUITE_P(Maneuvers, YawBiasWls, ::testing::Values(Overflight(), Loiter()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(YawBiasWlsErrors, FewerThanTwoBearings) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings = test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), 0);
  bearings.resize(1);
  const auto r = EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), 0.0, {});
  EXPECT_EQ(r.status, Status::kTooFewBearings);
  EXPECT_TRUE(std::isfinite(r.yaw_bias_rad));
}

TEST(YawBiasWlsErrors, RepeatedBearingIsSingular) {
  // N copies of one bearing cannot separate the GOI position from the bias.
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings = test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), 0);
  bearings.assign(10, bearings.front());
  const auto r = EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), 0.0, {});
  EXPECT_EQ(r.status, Status::kSingularNormalMatrix);
  EXPECT_NE(r.message.find("singular"), std::string::npos);
}

TEST(YawBiasWlsErrors, InvalidOptionsAreReported) {
  YawBiasWlsOptions o;
  o.max_iterations = 0;
  EXPECT_NE(o.Check(), "");
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings = test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), 0);
  EXPECT_EQ(EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), 0.0, o).status,
            Status::kInvalidInput);
}

TEST(YawBiasWlsErrors, IterationCapIsNoConvergence) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings =
      test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  YawBiasWlsOptions o;
  o.linearization = WlsLinearization::kIterated;
  o.max_iterations = 2;
  o.step_tolerance_rad = 1e-15;
  const auto r = EstimateYawBiasWls(bearings, Rbc, test::PaperNoise(), 0.0, o);
  EXPECT_EQ(r.status, Status::kNoConvergence);
  EXPECT_EQ(r.iterations, 2);
}

TEST(YawBiasWlsErrors, ZeroNoiseModelStillSolves) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings =
      test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  MeasurementNoise zero;
  zero.sigma_north_m = zero.sigma_east_m = zero.sigma_down_m = 0;
  zero.sigma_image_x = zero.sigma_image_y = 0;
  zero.sigma_pitch_rad = zero.sigma_roll_rad = zero.sigma_yaw_rad = 0;
  YawBiasWlsOptions o;
  o.linearization = WlsLinearization::kIterated;
  const auto r = EstimateYawBiasWls(bearings, Rbc, zero, 0.0, o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.yaw_bias_rad, kBias, 1e-6 * kBias);
}

}  // namespace
}  // namespace geoloc::estimator
