// Camera mounts (docs/conventions.md, "Fixed mounts" and "Gimbal"): the
// fixed mount's matrix against rotations computed by hand, the presets as
// its special cases to the bit, the gimbal's true angles against the
// geometry each mode asks for, and the loader's words for bad mount keys.
#include "geoloc/scenes/camera_mount.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_printer.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using test::Edited;
using test::ErrorOf;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

TEST(CameraMount, AzimuthZeroAndNinetyAreTheForwardAndSidePresetsToTheBit) {
  for (const double depression_deg : {0.0, 30.0, 45.0, 61.3, 89.0}) {
    const double beta = geometry::DegToRad(depression_deg);
    const Eigen::Matrix3d forward =
        geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, beta);
    const Eigen::Matrix3d side =
        geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, beta);
    const Eigen::Matrix3d fixed0 = BodyFromFixedMount(0.0, depression_deg, 0.0);
    const Eigen::Matrix3d fixed90 = BodyFromFixedMount(90.0, depression_deg, 0.0);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(fixed0(i, j), forward(i, j)) << depression_deg << " (" << i << "," << j << ")";
        EXPECT_EQ(fixed90(i, j), side(i, j)) << depression_deg << " (" << i << "," << j << ")";
      }
    }
    // And the scenario's presets go through the same matrices.
    CameraSpec c;
    c.depression_deg = depression_deg;
    c.mount = CameraMountKind::kSide;
    EXPECT_EQ(BodyFromCamera(c), side);
    c.mount = CameraMountKind::kFixed;
    c.azimuth_deg = 90.0;
    EXPECT_EQ(BodyFromCamera(c), side);
  }
}

TEST(CameraMount, FixedMountAgainstHandComputedAxes) {
  // Azimuth 180, depression 30: looking backwards (body -x) 30 deg down;
  // image x = body left (-y).
  const double c30 = std::cos(kPi / 6), s30 = std::sin(kPi / 6);
  const Eigen::Matrix3d back = BodyFromFixedMount(180.0, 30.0, 0.0);
  EXPECT_TRUE(back.col(2).isApprox(Eigen::Vector3d(-c30, 0.0, s30), 1e-15)) << back;
  EXPECT_TRUE(back.col(0).isApprox(Eigen::Vector3d(0.0, -1.0, 0.0), 1e-15)) << back;
  // Azimuth 45, depression 0: optical axis (1, 1, 0) / sqrt 2, image x
  // (-1, 1, 0) / sqrt 2, image y = body down.
  const double r = std::sqrt(0.5);
  const Eigen::Matrix3d diag = BodyFromFixedMount(45.0, 0.0, 0.0);
  EXPECT_TRUE(diag.col(2).isApprox(Eigen::Vector3d(r, r, 0.0), 1e-15)) << diag;
  EXPECT_TRUE(diag.col(0).isApprox(Eigen::Vector3d(-r, r, 0.0), 1e-15)) << diag;
  EXPECT_TRUE(diag.col(1).isApprox(Eigen::Vector3d(0.0, 0.0, 1.0), 1e-15)) << diag;
  // Roll 90 about the optical axis of the forward mount at depression 0:
  // the optical axis stays body x; image x turns to the old image y (body
  // down), image y to the old -x (body left).
  const Eigen::Matrix3d rolled = BodyFromFixedMount(0.0, 0.0, 90.0);
  EXPECT_EQ(rolled.col(2), Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(rolled.col(0), Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(rolled.col(1), Eigen::Vector3d(0.0, -1.0, 0.0));
  // Every mount is a rotation.
  const Eigen::Matrix3d any = BodyFromFixedMount(-37.0, 52.0, 11.0);
  EXPECT_TRUE((any.transpose() * any).isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_NEAR(any.determinant(), 1.0, 1e-15);
}

TEST(CameraMount, GimbalIsTheFixedMountAtPanAndTilt) {
  const GimbalAngles a{geometry::DegToRad(120.0), geometry::DegToRad(35.0)};
  EXPECT_TRUE(BodyFromGimbal(a).isApprox(BodyFromFixedMount(120.0, 35.0, 0.0), 1e-15));
  // Optical axis in body: (cos tilt cos pan, cos tilt sin pan, sin tilt).
  const Eigen::Vector3d axis(std::cos(a.tilt_rad) * std::cos(a.pan_rad),
                             std::cos(a.tilt_rad) * std::sin(a.pan_rad), std::sin(a.tilt_rad));
  EXPECT_TRUE(BodyFromGimbal(a).col(2).isApprox(axis, 1e-15));
}

// A gimbal scenario on a banked, jittered orbit, to test each mode against.
Scenario GimbalOrbit(const std::string& gimbal_block) {
  const std::string text = Edited("  mount: forward\n", "  mount: gimbal\n" + gimbal_block);
  std::string orbit = text;
  const std::string line = "  path: line\n  line:\n    length_m: 100\n";
  orbit.replace(orbit.find(line), line.size(),
                "  path: orbit\n  speed_mps: 8\n  bank: true\n"
                "  orbit: {radius_m: 60, turns: 1}\n"
                "  jitter: {sigma_deg: 2, bandwidth_hz: 1, seed: 3}\n");
  return LoadScenarioFromString(orbit, "gimbal.yaml");
}

TEST(GimbalModes, PointAtPutsTheAimPointOnTheOpticalAxis) {
  const Scenario s = GimbalOrbit(
      "  gimbal: {mode: point_at, aim: point, point: {north_m: 5, "
      "east_m: -7, down_m: 1}}\n");
  const Eigen::Vector3d p(5.0, -7.0, 1.0);
  for (double t = 0.0; t < 40.0; t += 3.7) {
    const geometry::Rigid3d cam = TruthNavFromCamera(s, t);
    const Eigen::Vector3d in_camera = cam.InverseApply(p);
    EXPECT_GT(in_camera.z(), 0.0);
    EXPECT_NEAR(in_camera.x() / in_camera.z(), 0.0, 1e-12) << t;
    EXPECT_NEAR(in_camera.y() / in_camera.z(), 0.0, 1e-12) << t;
  }
}

TEST(GimbalModes, HoldDepressionIsStabilisedAgainstPitchAndRoll) {
  const Scenario s =
      GimbalOrbit("  gimbal: {mode: hold_depression, azimuth_deg: 90, depression_deg: 30}\n");
  const Trajectory trajectory(s.flight);
  for (double t = 0.0; t < 40.0; t += 2.9) {
    const TruthPose pose = trajectory.At(t);
    ASSERT_GT(std::abs(pose.roll_rad), geometry::DegToRad(0.5));  // banked and jittered
    const Eigen::Vector3d axis = TruthNavFromCamera(s, t).rotation.col(2);
    EXPECT_NEAR(std::asin(axis.z()), geometry::DegToRad(30.0), 1e-12) << t;
    // 90 deg clockwise from the heading.
    EXPECT_NEAR(geometry::WrapAngle(std::atan2(axis.y(), axis.x()) - pose.yaw_rad),
                geometry::DegToRad(90.0), 1e-12)
        << t;
  }
}

TEST(GimbalModes, ScheduleInterpolatesLinearlyAndHoldsItsEnds) {
  const Scenario s = GimbalOrbit(
      "  gimbal:\n    mode: schedule\n    schedule:\n"
      "      - {time_s: 2, pan_deg: 10, tilt_deg: 20}\n"
      "      - {time_s: 6, pan_deg: 50, tilt_deg: 60}\n");
  auto at = [&](double t) {
    TruthPose pose;
    pose.time_s = t;
    return TrueGimbalAngles(s, pose);
  };
  EXPECT_NEAR(geometry::RadToDeg(at(0.0).pan_rad), 10.0, 1e-12);
  EXPECT_NEAR(geometry::RadToDeg(at(3.0).pan_rad), 20.0, 1e-12);
  EXPECT_NEAR(geometry::RadToDeg(at(3.0).tilt_rad), 30.0, 1e-12);
  EXPECT_NEAR(geometry::RadToDeg(at(9.0).tilt_rad), 60.0, 1e-12);
}

TEST(GimbalModes, TheCommandIsClampedToTheAngleLimits) {
  // The point is behind and below; the pan cannot turn past +-30 deg.
  const Scenario s = GimbalOrbit(
      "  gimbal: {mode: point_at, aim: goi, pan_min_deg: -30, pan_max_deg: 30, "
      "tilt_max_deg: 40}\n");
  const Trajectory trajectory(s.flight);
  for (double t = 0.0; t < 40.0; t += 1.3) {
    const GimbalAngles a = TrueGimbalAngles(s, trajectory.At(t));
    EXPECT_LE(std::abs(a.pan_rad), geometry::DegToRad(30.0) + 1e-15) << t;
    EXPECT_LE(a.tilt_rad, geometry::DegToRad(40.0) + 1e-15) << t;
  }
}

TEST(GimbalLoader, BadKeysNameTheKeyAndTheFix) {
  auto with = [](const std::string& mount_lines) {
    return ErrorOf(Edited("  mount: forward\n", mount_lines));
  };
  EXPECT_THAT(with("  mount: gimbal\n"),
              HasSubstr("missing required key 'gimbal' in 'camera' (mount: gimbal needs"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {aim: goi}\n"),
              HasSubstr("missing required key 'mode' in 'camera.gimbal'"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {mode: look_around}\n"),
              HasSubstr("camera.gimbal.mode: unknown value 'look_around' (allowed: point_at, "
                        "hold_depression, schedule)"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {mode: point_at, depression_deg: 30}\n"),
              HasSubstr("camera.gimbal.depression_deg is only used with mode: hold_depression "
                        "(mode is point_at); remove it or change the mode"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {mode: point_at, aim: point}\n"),
              HasSubstr("missing required key 'point' in 'camera.gimbal' (aim: point needs"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {mode: schedule}\n"),
              HasSubstr("missing required key 'schedule' in 'camera.gimbal'"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal:\n    mode: schedule\n    schedule:\n"
                   "      - {time_s: 3, pan_deg: 0, tilt_deg: 45}\n"
                   "      - {time_s: 1, pan_deg: 0, tilt_deg: 45}\n"),
              HasSubstr("camera.gimbal.schedule[1].time_s must be after the entry before it"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal:\n    mode: schedule\n    tilt_max_deg: 60\n"
                   "    schedule: [{time_s: 0, pan_deg: 0, tilt_deg: 75}]\n"),
              HasSubstr("camera.gimbal.schedule[0].tilt_deg must be within the tilt limits [0, "
                        "60] degrees (got 75)"));
  EXPECT_THAT(with("  mount: gimbal\n  gimbal: {mode: hold_depression, report: {sigma_pan_deg: "
                   "-1}}\n"),
              HasSubstr("camera.gimbal.report.sigma_pan_deg and sigma_tilt_deg must be in [0, "
                        "30] degrees"));
  EXPECT_THAT(with("  mount: gimbal\n  depression_deg: 30\n  gimbal: {mode: hold_depression}\n"),
              HasSubstr("camera.depression_deg is for fixed mounts; a gimbal holds a depression "
                        "with camera.gimbal.mode: hold_depression"));
  EXPECT_THAT(with("  mount: side\n  azimuth_deg: 45\n"),
              HasSubstr("camera.azimuth_deg is only used with mount: fixed"));
  EXPECT_THAT(with("  mount: forward\n  gimbal: {mode: point_at}\n"),
              HasSubstr("camera.gimbal is only used with mount: gimbal"));
  EXPECT_THAT(with("  mount: fixed\n  azimuth_deg: 400\n"),
              HasSubstr("camera.azimuth_deg must be in [-360, 360] degrees (got 400)"));
}

TEST(GimbalLoader, TheResolvedPrintLoadsBackToTheSameMount) {
  for (const std::string& block :
       {std::string("  mount: gimbal\n  gimbal:\n    mode: schedule\n    schedule:\n"
                    "      - {time_s: 0, pan_deg: -20, tilt_deg: 30}\n"
                    "      - {time_s: 5, pan_deg: 40, tilt_deg: 50}\n"
                    "    report: {bias_pan_deg: 0.5, sigma_tilt_deg: 0.2}\n"),
        std::string("  mount: gimbal\n  gimbal: {mode: point_at, aim: point, point: {north_m: "
                    "3, east_m: 4, down_m: 0}, pan_min_deg: -90, pan_max_deg: 90}\n"),
        std::string("  mount: gimbal\n  gimbal: {mode: hold_depression, azimuth_deg: -30, "
                    "depression_deg: 40}\n"),
        std::string("  mount: fixed\n  azimuth_deg: 30\n  depression_deg: 50\n  roll_deg: 5\n")}) {
    const Scenario a = LoadScenarioFromString(Edited("  mount: forward\n", block), "a.yaml");
    const std::string printed = PrintResolvedScenario(a);
    const Scenario b = LoadScenarioFromString(printed, "printed.yaml");
    EXPECT_EQ(PrintResolvedScenario(b), printed) << printed;
    EXPECT_EQ(b.camera.mount, a.camera.mount);
    const Trajectory trajectory(a.flight);
    for (double t : {0.0, 2.5, 5.0}) {
      EXPECT_EQ(TrueBodyFromCamera(a, trajectory.At(t)), TrueBodyFromCamera(b, trajectory.At(t)))
          << printed;
    }
  }
}

}  // namespace
}  // namespace geoloc::scenes
