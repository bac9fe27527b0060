// The gimbal's slew-rate limit (camera.gimbal.max_rate_deg_s; camera_pose.h,
// GimbalTrack): a step in the schedule followed at exactly the rate (the
// analytic ramp), the pan the short way across +-180 deg and through its
// limits' range otherwise, the same angles whatever the frames that sample
// them, no limit (or one never reached) the command to the bit, and the
// loader's and Scenario::Check's words for a bad rate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

// kMinimal (a 100 m line at 3.44 m/s, 29 s) with a gimbal block.
Scenario WithGimbal(const std::string& gimbal_block) {
  return LoadScenarioFromString(Edited("  mount: forward\n", "  mount: gimbal\n" + gimbal_block),
                                "gimbal.yaml");
}

// A step at t = 2 s: pan 0 -> 60 deg and tilt 30 -> 50 deg within 1 ms (the
// schedule's times must increase), far faster than the limit.
std::string StepSchedule(double rate_deg_s, const std::string& pan_limits = "") {
  return "  gimbal:\n    mode: schedule\n    max_rate_deg_s: " + std::to_string(rate_deg_s) + "\n" +
         pan_limits +
         "    schedule:\n"
         "      - {time_s: 0, pan_deg: 0, tilt_deg: 30}\n"
         "      - {time_s: 2, pan_deg: 0, tilt_deg: 30}\n"
         "      - {time_s: 2.001, pan_deg: 60, tilt_deg: 50}\n";
}

double PanDeg(const GimbalTrack& track, const Trajectory& trajectory, double t) {
  return geometry::RadToDeg(track.At(trajectory.At(t)).pan_rad);
}
double TiltDeg(const GimbalTrack& track, const Trajectory& trajectory, double t) {
  return geometry::RadToDeg(track.At(trajectory.At(t)).tilt_rad);
}

TEST(GimbalRate, AStepIsFollowedAtExactlyTheRate) {
  const double rate = 25.0;  // deg/s: 60 deg of pan take 2.4 s, 20 deg of tilt 0.8 s
  const Scenario s = WithGimbal(StepSchedule(rate));
  const GimbalTrack track(s);
  ASSERT_TRUE(track.rate_limited());
  const Trajectory trajectory(s.flight);
  // Times off the servo's 10 ms grid and off any frame rate's.
  for (double t = 0.0; t < 8.0; t += 0.0173) {
    if (t > 2.0 && t < 2.001) continue;  // inside the commanded 1 ms ramp
    const double since = std::max(0.0, t - 2.0);
    EXPECT_NEAR(PanDeg(track, trajectory, t), std::min(60.0, rate * since), 1e-9) << t;
    EXPECT_NEAR(TiltDeg(track, trajectory, t), 30.0 + std::min(20.0, rate * since), 1e-9) << t;
  }
  // Caught up, the angles are the command to the bit.
  const TruthPose late = trajectory.At(5.0);
  EXPECT_EQ(track.At(late).pan_rad, CommandedGimbalAngles(s, late).pan_rad);
  EXPECT_EQ(track.At(late).tilt_rad, CommandedGimbalAngles(s, late).tilt_rad);
  // The free function gives the same (integrating the flight itself).
  const TruthPose mid = trajectory.At(3.3);
  EXPECT_EQ(TrueGimbalAngles(s, mid).pan_rad, track.At(mid).pan_rad);
}

TEST(GimbalRate, TheAnglesAreAFunctionOfTimeNotOfTheFrames) {
  const Scenario a = WithGimbal(StepSchedule(25.0));
  Scenario b = a;
  b.camera.frame_rate_hz = 7.0;  // another sampling of the same flight
  const Trajectory trajectory(a.flight);
  const GimbalTrack ta(a), tb(b);
  for (const double t : {1.0, 2.0, 3.0, 4.0}) {  // frames of both 4 Hz and 7 Hz
    EXPECT_EQ(ta.At(trajectory.At(t)).pan_rad, tb.At(trajectory.At(t)).pan_rad) << t;
    EXPECT_EQ(ta.At(trajectory.At(t)).tilt_rad, tb.At(trajectory.At(t)).tilt_rad) << t;
  }
  // The truth camera of the renderer and the synthetic mode goes through it.
  const TruthPose p = trajectory.At(2.5);
  EXPECT_EQ(TruthNavFromCamera(a, ta, 2.5).rotation,
            NavFromCamera(p, BodyFromGimbal(ta.At(p))).rotation);
  EXPECT_NEAR(geometry::RadToDeg(ta.At(p).pan_rad), 12.5, 1e-9);
}

TEST(GimbalRate, PanTakesTheShortWayAcrossTheBackOnlyWhenItCan) {
  const std::string step =
      "    schedule:\n"
      "      - {time_s: 0, pan_deg: 170, tilt_deg: 30}\n"
      "      - {time_s: 2, pan_deg: 170, tilt_deg: 30}\n"
      "      - {time_s: 2.001, pan_deg: -170, tilt_deg: 30}\n";
  const double rate = 10.0;
  // Full circle: +20 deg through 180.
  const Scenario full =
      WithGimbal("  gimbal:\n    mode: schedule\n    max_rate_deg_s: 10\n" + step);
  const Trajectory trajectory(full.flight);
  const GimbalTrack a(full);
  for (double t = 2.01; t < 6.0; t += 0.037) {
    const double expected = 170.0 + std::min(20.0, rate * (t - 2.0));
    EXPECT_NEAR(geometry::RadToDeg(geometry::WrapAngle(
                    geometry::DegToRad(PanDeg(a, trajectory, t)) - geometry::DegToRad(expected))),
                0.0, 1e-9)
        << t;
  }
  // Stops at +-175 deg: the 340 deg the long way, within them.
  const Scenario stops = WithGimbal(
      "  gimbal:\n    mode: schedule\n    max_rate_deg_s: 10\n    pan_min_deg: -175\n"
      "    pan_max_deg: 175\n" +
      step);
  const GimbalTrack b(stops);
  for (double t = 2.01; t < 29.0; t += 0.37) {
    const double pan = PanDeg(b, trajectory, t);
    EXPECT_NEAR(pan, std::max(-170.0, 170.0 - rate * (t - 2.0)), 1e-9) << t;
    EXPECT_LE(std::abs(pan), 175.0);
  }
}

TEST(GimbalRate, NoLimitOrOneNeverReachedIsTheCommandToTheBit) {
  for (const char* block :
       {"  gimbal: {mode: point_at, aim: goi}\n",
        "  gimbal: {mode: hold_depression, azimuth_deg: 30, depression_deg: 40}\n",
        // A sweep of 10 deg/s under a limit of 30 deg/s.
        "  gimbal:\n    mode: schedule\n    max_rate_deg_s: 30\n    schedule:\n"
        "      - {time_s: 0, pan_deg: -50, tilt_deg: 30}\n"
        "      - {time_s: 10, pan_deg: 50, tilt_deg: 40}\n"}) {
    const Scenario s = WithGimbal(block);
    const GimbalTrack track(s);
    EXPECT_EQ(track.rate_limited(), s.camera.gimbal.max_rate_deg_s > 0.0);
    const Trajectory trajectory(s.flight);
    for (int k = 0; k < FrameCount(s); ++k) {
      const TruthPose pose = trajectory.At(FrameTime(s, k));
      const GimbalAngles command = CommandedGimbalAngles(s, pose);
      EXPECT_EQ(track.At(pose).pan_rad, command.pan_rad) << block << k;
      EXPECT_EQ(track.At(pose).tilt_rad, command.tilt_rad) << block << k;
      EXPECT_EQ(TrueGimbalAngles(s, pose).pan_rad, command.pan_rad) << block << k;
    }
  }
}

TEST(GimbalRate, BadRatesNameTheKey) {
  auto with = [](const std::string& gimbal) {
    return ErrorOf(Edited("  mount: forward\n", "  mount: gimbal\n" + gimbal));
  };
  EXPECT_THAT(with("  gimbal: {mode: point_at, max_rate_deg_s: -5}\n"),
              HasSubstr("camera.gimbal.max_rate_deg_s must be in [0, 100000] deg/s (0 = "
                        "unlimited; got -5)"));
  EXPECT_THAT(with("  gimbal: {mode: point_at, max_rate_deg_s: .nan}\n"),
              HasSubstr("camera.gimbal.max_rate_deg_s must be in"));
  EXPECT_THAT(ErrorOf(Edited("  mount: forward\n",
                             "  mount: side\n  gimbal: {mode: point_at, "
                             "max_rate_deg_s: 5}\n")),
              HasSubstr("camera.gimbal is only used with mount: gimbal"));
  // The servo's steps are bounded: 10000 s of flight at most, with a limit.
  const std::string long_flight = Edited(
      "  mount: forward\n", "  mount: gimbal\n  gimbal: {mode: point_at, max_rate_deg_s: 5}\n");
  EXPECT_THAT(ErrorOf(long_flight, {"flight.line.length_m=40000"}),
              HasSubstr("camera.gimbal.max_rate_deg_s: a rate-limited gimbal is followed from t "
                        "= 0 in steps of 0.01 s, at most 1000000 (10000 s of flight), but the "
                        "flight lasts 11627.90698 s"));
  EXPECT_EQ(ErrorOf(long_flight, {"flight.line.length_m=40000", "camera.gimbal.max_rate_deg_s=0"}),
            "");
}

TEST(GimbalRate, TheResolvedPrintCarriesTheRateAndLoadsBack) {
  const Scenario a = WithGimbal(StepSchedule(25.0));
  const std::string printed = PrintResolvedScenario(a);
  EXPECT_THAT(printed, HasSubstr("max_rate_deg_s: 25"));
  const Scenario b = LoadScenarioFromString(printed, "printed.yaml");
  EXPECT_EQ(b.camera.gimbal.max_rate_deg_s, 25.0);
  EXPECT_THAT(PrintResolvedScenario(WithGimbal("  gimbal: {mode: point_at}\n")),
              HasSubstr("max_rate_deg_s: 0"));
}

}  // namespace
}  // namespace geoloc::scenes
