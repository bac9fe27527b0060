#include "geoloc/estimator/relative_altitude.h"

#include <gtest/gtest.h>

#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

const double kBias = 30.0 * M_PI / 180;

TEST(OverflightAltitude, NoiseFreeRecoversHForBothRectifications) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d(0, 3, 0), kBias);
  for (auto rect :
       {OverflightRectification::kMountOnly, OverflightRectification::kMeasuredAttitude}) {
    OverflightAltitudeOptions o;
    o.rectification = rect;
    const RelativeAltitudeResult r = EstimateOverflightAltitude(bearings, Rbc, o);
    ASSERT_EQ(r.status, Status::kOk) << r.message;
    EXPECT_NEAR(r.h_m, -45.0, 45.0 * 1e-9) << OverflightRectificationName(rect);
    EXPECT_NEAR(r.reference_down_m, -45.0, 1e-12);
    EXPECT_GT(r.pairs_used, 0);
    // D_pt = int(N/2) V / f_GPS (eq (10)).
    EXPECT_NEAR(r.baseline_threshold_m, static_cast<int>(bearings.size() / 2) * 3.44 / 4, 1e-12);
  }
}

TEST(OverflightAltitude, MeasuredAttitudeRectificationUsesPitch) {
  // A pitched truth frame: only the measured-attitude reading is exact.
  auto frames = test::OverflightFrames();
  for (auto& f : frames) f.attitude.pitch_rad = 3.0 * M_PI / 180;
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto bearings = test::ExactBearings(frames, Rbc, Eigen::Vector3d::Zero(), kBias);
  OverflightAltitudeOptions o;
  o.rectification = OverflightRectification::kMeasuredAttitude;
  EXPECT_NEAR(EstimateOverflightAltitude(bearings, Rbc, o).h_m, -45.0, 1e-8);
  o.rectification = OverflightRectification::kMountOnly;
  EXPECT_GT(std::abs(EstimateOverflightAltitude(bearings, Rbc, o).h_m + 45.0), 0.5);
}

TEST(OverflightAltitude, NoPairOverTheBaselineIsAnError) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  OverflightAltitudeOptions o;
  o.l1 = 10000;
  const auto r = EstimateOverflightAltitude(bearings, Rbc, o);
  EXPECT_EQ(r.status, Status::kNoStereoPair);
  EXPECT_NE(r.message.find("D_pt"), std::string::npos);
}

TEST(OverflightAltitude, FewerThanTwoBearings) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  auto bearings = test::ExactBearings(test::OverflightFrames(), Rbc, Eigen::Vector3d::Zero(), 0);
  bearings.resize(1);
  EXPECT_EQ(EstimateOverflightAltitude(bearings, Rbc, {}).status, Status::kTooFewBearings);
}

TEST(LoiterAltitude, NoiseFreeWithTheTrueBiasRecoversH) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), Rbc, Eigen::Vector3d::Zero(), kBias);
  ASSERT_GT(bearings.size(), 300u);
  const RelativeAltitudeResult r = EstimateLoiterAltitude(bearings, Rbc, kBias, {});
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.h_m, -45.0, 45.0 * 1e-9);
  EXPECT_NEAR(r.h_spread_m, 0.0, 1e-6);
  // Uncorrected, the rays miss each other and h is wrong (why eq (16) iterates).
  EXPECT_GT(std::abs(EstimateLoiterAltitude(bearings, Rbc, 0.0, {}).h_m + 45.0), 1.0);
}

TEST(LoiterAltitude, ParallelRaysAreRejected) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  auto bearings = test::ExactBearings(test::LoiterFrames(), Rbc, Eigen::Vector3d::Zero(), 0);
  // The same view repeated at later times: every pair is parallel.
  std::vector<Bearing> same(4, bearings.front());
  for (int i = 0; i < 4; ++i) same[i].nav.time_s = 100.0 * i;
  LoiterAltitudeOptions o;
  o.l2 = 1;
  const auto r = EstimateLoiterAltitude(same, Rbc, 0.0, o);
  EXPECT_EQ(r.status, Status::kNoStereoPair);
  EXPECT_EQ(r.pairs_rejected, 6);
  EXPECT_TRUE(std::isfinite(r.h_m));
}

}  // namespace
}  // namespace geoloc::estimator
