// scenario check's analysis (harness/feasibility.h) against views computed
// by hand: the frames a forward camera sees the GOI from the pinhole's
// vertical field of view, a tag's size f x size / range, the paper's stereo
// pairs counted over exact baselines, and the three failures of issue 16.
#include "geoloc/harness/feasibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

// A forward camera flying due north at 45 m, 4 m/s and 4 Hz, so that frame
// k is at north -100 + k exactly and every baseline is a whole number of
// metres; 640 x 480 at a horizontal 30 deg field of view.
const char* const kOverflight =
    "maneuver: overflight\n"
    "camera: {mount: forward, depression_deg: 45, frame_rate_hz: 4, width_px: 640, height_px: "
    "480, fov_deg: 30}\n"
    "flight: {path: line, altitude_m: 45, speed_mps: 4, line: {start_north_m: -100, length_m: "
    "115}}\n"
    "sensors: {gps_rate_hz: 4}\n"
    "goi: {}\n"
    "target: {north_m: 58, east_m: 5, shot_time_s: 28}\n";

scenes::Scenario Load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return scenes::LoadScenarioFromString(text, "test.yaml", overrides);
}

double FocalPx() { return 320.0 / std::tan(15.0 * kPi / 180.0); }

// The GOI (north 0, on the ground) seen from north n, 45 m up: its line of
// sight is alpha = atan2(45, -n) below the horizon, and in the vertical
// plane of the optical axis (45 deg down) its image row is
// cy + f tan(alpha - 45 deg); the 480 rows span cy +- 240.
bool GoiInViewByHand(double north_m) {
  const double alpha = std::atan2(45.0, -north_m);
  return std::abs(FocalPx() * std::tan(alpha - 45.0 * kPi / 180.0)) <= 240.0;
}

TEST(Feasibility, FramesInViewOfAForwardCameraMatchThePinholeByHand) {
  const FeasibilityReport r = AnalyzeFeasibility(Load(kOverflight), false);
  ASSERT_EQ(r.frame_count, 116);  // 115 m / 4 m/s at 4 Hz: t = 0 .. 28.75 s
  int count = 0, first = -1, last = -1;
  for (int k = 0; k < r.frame_count; ++k) {
    if (!GoiInViewByHand(-100.0 + k)) continue;
    ++count;
    if (first < 0) first = k;
    last = k;
  }
  ASSERT_GT(count, 10);
  EXPECT_EQ(r.goi.frames_in_view, count);
  EXPECT_EQ(r.goi.first_frame, first);
  EXPECT_EQ(r.goi.last_frame, last);
  EXPECT_EQ(r.goi.frames_usable, count);  // a point is measured whenever in view
  EXPECT_EQ(r.goi_bearings, count);
  // The nearest in-view frame is the last one before the GOI passes out of
  // the bottom of the image; the farthest the first.
  EXPECT_EQ(r.goi.closest_frame, last);
  EXPECT_NEAR(r.goi.closest_range_m, std::hypot(45.0, -100.0 + last), 1e-9);
  EXPECT_EQ(r.goi.farthest_frame, first);
  EXPECT_NEAR(r.goi.farthest_range_m, std::hypot(45.0, -100.0 + first), 1e-9);
}

TEST(Feasibility, StereoPairsAreThePapersPairsOverTheBaseline) {
  const FeasibilityReport r = AnalyzeFeasibility(Load(kOverflight), false);
  // Eq (10): D_pt = l1 V / f_GPS with l1 = int(N/2): the frames are 1 m
  // apart, so a pair (i, j) passes when j - i >= N/2 (every disparity is
  // positive in a noise-free overflight): sum over k = N/2 .. N-1 of N - k.
  const int n = r.goi_bearings;
  const int m = n / 2;
  EXPECT_DOUBLE_EQ(r.baseline_threshold_m, m * 4.0 / 4.0);
  EXPECT_EQ(r.stereo_pairs, (n - m) * (n - m + 1) / 2);
  // A threshold over the whole track leaves none.
  const FeasibilityReport none =
      AnalyzeFeasibility(Load(kOverflight, {"estimator.l1=" + std::to_string(n)}), false);
  EXPECT_EQ(none.stereo_pairs, 0);
  EXPECT_FALSE(none.Feasible());
  EXPECT_THAT(none.warnings.front().message, HasSubstr("no stereo pair"));
  EXPECT_THAT(none.warnings.front().message, HasSubstr("lower l1"));
}

std::string WithTags(const std::string& goi_size_m, const std::string& target_size_m) {
  return std::string(kOverflight) +
         "world:\n"
         "  tags:\n"
         "    - {id: 0, size_m: " +
         goi_size_m +
         ", role: goi}\n"
         "    - {id: 1, size_m: " +
         target_size_m + ", north_m: 58, east_m: 5, role: target}\n";
}

TEST(Feasibility, TagSizeIsFocalLengthTimesSizeOverRange) {
  const FeasibilityReport r = AnalyzeFeasibility(Load(WithTags("1.5", "1.5")), true);
  ASSERT_EQ(r.tags.size(), 2u);
  const ObjectFeasibility& goi = r.tags[0];
  EXPECT_EQ(goi.frames_in_view, r.goi.frames_in_view);
  EXPECT_NEAR(goi.closest_size_px, FocalPx() * 1.5 / goi.closest_range_m, 1e-9);
  EXPECT_NEAR(goi.farthest_size_px, FocalPx() * 1.5 / goi.farthest_range_m, 1e-9);
  EXPECT_NEAR(goi.closest_range_m, r.goi.closest_range_m, 1e-12);
  EXPECT_DOUBLE_EQ(goi.min_size_px, 24.0);    // 3 px a cell, 8 cells across tag36h11
  EXPECT_DOUBLE_EQ(goi.floor_size_px, 12.0);  // 1.5 px a cell
  // In rendered mode the GOI's bearings are its tag's usable frames.
  EXPECT_EQ(r.goi_bearings, goi.frames_usable);
  EXPECT_GT(r.goi_bearings, 10);
  EXPECT_TRUE(r.Feasible()) << FormatFeasibility(r);
}

TEST(Feasibility, SmallGoiTagIsInViewButNotDetected) {
  // Issue 16: "0.4 m tags that were in view but too small to detect were
  // reported as 'the GOI is in view in 0 frames'".
  const FeasibilityReport r = AnalyzeFeasibility(Load(WithTags("0.4", "1.5")), true);
  const ObjectFeasibility& goi = r.tags[0];
  ASSERT_GT(goi.frames_in_view, 10);
  const double largest_px = FocalPx() * 0.4 / goi.closest_range_m;
  ASSERT_LT(largest_px, 12.0);
  EXPECT_EQ(goi.frames_usable, 0);
  EXPECT_FALSE(r.Feasible());
  const std::string px = std::to_string(static_cast<int>(std::lround(largest_px)));
  EXPECT_THAT(
      r.warnings.front().message,
      HasSubstr("the GOI is in view in " + std::to_string(goi.frames_in_view) +
                " frames, detected in 0: 0.4 m tag is " + px + " px, below ~24 px for tag36h11"));
  EXPECT_THAT(r.warnings.front().message, HasSubstr("set world.tags[0].size_m to at least"));
  // The same tags judged for the synthetic mode: points, measured in view.
  EXPECT_TRUE(AnalyzeFeasibility(Load(WithTags("0.4", "1.5")), false).Feasible());
}

TEST(Feasibility, SideCameraOnACounterclockwiseArcLooksAwayFromTheCircle) {
  const std::string loiter = std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml";
  // Clockwise (the paper's): the GOI at the centre is 13.3 deg below the
  // axis at every point of the circle, inside the +-15 deg of the view.
  const FeasibilityReport cw = AnalyzeFeasibility(scenes::LoadScenario(loiter), false);
  EXPECT_EQ(cw.goi.frames_in_view, cw.frame_count);
  EXPECT_GT(cw.stereo_pairs, 0);
  EXPECT_TRUE(cw.Feasible()) << FormatFeasibility(cw);

  const FeasibilityReport ccw = AnalyzeFeasibility(
      scenes::LoadScenario(loiter, {"flight.arc.direction=counterclockwise"}), false);
  EXPECT_EQ(ccw.goi.frames_in_view, 0);
  ASSERT_FALSE(ccw.Feasible());
  EXPECT_EQ(ccw.warnings.front().subject, "goi");
  EXPECT_THAT(ccw.warnings.front().message, HasSubstr("looks away from the circle"));
  EXPECT_THAT(ccw.warnings.front().message, HasSubstr("set flight.arc.direction: clockwise"));
}

TEST(Feasibility, GoiOffTheTrackIsNeverInViewAndTheMessageSaysWhere) {
  const FeasibilityReport r = AnalyzeFeasibility(Load(kOverflight, {"goi.east_m=200"}), false);
  EXPECT_EQ(r.goi.frames_in_view, 0);
  ASSERT_FALSE(r.Feasible());
  EXPECT_THAT(r.warnings.front().message, HasSubstr("the GOI is in view in 0 frames"));
  EXPECT_THAT(r.warnings.front().message, HasSubstr("outside the 640 x 480 image"));
  // Behind a forward camera for the whole flight: it looks away.
  const FeasibilityReport behind =
      AnalyzeFeasibility(Load(kOverflight, {"goi.north_m=-150"}), false);
  EXPECT_THAT(behind.warnings.front().message, HasSubstr("behind the UAV in every frame"));
}

TEST(Feasibility, ShotTimeSnapsToTheNearestFrameAndTheSuggestionWorks) {
  // 28.1 s at 4 Hz snaps to frame 112 (t = 28 s).
  const FeasibilityReport r =
      AnalyzeFeasibility(Load(kOverflight, {"target.shot_time_s=28.1"}), false);
  EXPECT_EQ(r.shot_frame, 112);
  EXPECT_DOUBLE_EQ(r.shot_frame_time_s, 28.0);
  // The target at north 58 is in view only when far enough from it; at the
  // start of the flight it is 158 m ahead, above the view.
  const FeasibilityReport early =
      AnalyzeFeasibility(Load(kOverflight, {"target.shot_time_s=0"}), false);
  ASSERT_FALSE(early.target_at_shot);
  ASSERT_FALSE(early.Feasible());
  const std::string message = early.warnings.back().message;
  EXPECT_THAT(message, HasSubstr("snaps to the nearest frame"));
  const auto at = message.find("set target.shot_time_s: ");
  ASSERT_NE(at, std::string::npos) << message;
  const double suggested = std::stod(message.substr(at + 24));
  const FeasibilityReport fixed = AnalyzeFeasibility(
      Load(kOverflight, {"target.shot_time_s=" + std::to_string(suggested)}), false);
  EXPECT_TRUE(fixed.target_at_shot);
  EXPECT_TRUE(fixed.Feasible()) << FormatFeasibility(fixed);
}

TEST(Feasibility, BundledScenesAndTemplatesAreFeasible) {
  namespace fs = std::filesystem;
  int checked = 0;
  for (const char* dir : {"scenes/paper", "scenes/tags", "scenes/templates"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(GEOLOC_SOURCE_DIR) / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      const scenes::Scenario s = scenes::LoadScenario(entry.path().string());
      const FeasibilityReport r = AnalyzeFeasibility(s, s.has_world);
      EXPECT_TRUE(r.Feasible()) << entry.path() << "\n" << FormatFeasibility(r);
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);
}

// A rate-limited gimbal's lag behind its command against the analytic one:
// a 60 deg pan step at t = 2 s with the optical axis on the horizon (tilt
// 0, so the angle between the true and commanded axes is the pan
// difference), followed at 10 deg/s: the lag is 60 - 10 (t - 2) deg, over
// the narrower half field of view (vertical, atan(240 / f) = 11.36 deg)
// until t = 6.86 s.
TEST(Feasibility, ARateLimitedGimbalThatLagsItsAimIsAWarning) {
  std::string text = kOverflight;
  const std::string camera = "camera: {mount: forward, depression_deg: 45, ";
  text.replace(text.find(camera), camera.size(),
               "camera: {mount: gimbal, gimbal: {mode: schedule, max_rate_deg_s: 10, schedule: "
               "[{time_s: 0, pan_deg: 0, tilt_deg: 0}, {time_s: 2, pan_deg: 0, tilt_deg: 0}, "
               "{time_s: 2.001, pan_deg: 60, tilt_deg: 0}]}, ");
  const FeasibilityReport r = AnalyzeFeasibility(Load(text), false);
  ASSERT_TRUE(r.gimbal_lag);
  const GimbalLag& g = *r.gimbal_lag;
  const double half_fov_deg = std::atan(240.0 / FocalPx()) * 180.0 / kPi;
  EXPECT_NEAR(g.half_fov_deg, half_fov_deg, 1e-9);
  // Frames at 4 Hz: 9 (t = 2.25 s, lag 57.5 deg) to 27 (t = 6.75 s, 12.5 deg).
  EXPECT_EQ(g.first_over, 9);
  EXPECT_EQ(g.last_over, 27);
  EXPECT_EQ(g.frames_over, 19);
  EXPECT_EQ(g.max_lag_frame, 9);
  EXPECT_NEAR(g.max_lag_deg, 57.5, 1e-9);
  bool warned = false;
  for (const FeasibilityWarning& w : r.warnings) {
    if (w.subject != "camera.gimbal") continue;
    warned = true;
    EXPECT_FALSE(w.fatal);
    EXPECT_THAT(w.message, HasSubstr("camera.gimbal.max_rate_deg_s 10 deg/s: the camera lags its "
                                     "aim by more than half the field of view"));
    EXPECT_THAT(w.message, HasSubstr("in 19 frames, from t = 2.25 to 6.75 s (at most 57.5 deg"));
  }
  EXPECT_TRUE(warned) << FormatFeasibility(r);
  EXPECT_THAT(FormatFeasibility(r), HasSubstr("gimbal lag behind its aim (max_rate_deg_s 10)"));
  // Fast enough, it keeps up: no lag at all and no warning.
  const FeasibilityReport fast =
      AnalyzeFeasibility(Load(text, {"camera.gimbal.max_rate_deg_s=100000"}), false);
  ASSERT_TRUE(fast.gimbal_lag);
  EXPECT_EQ(fast.gimbal_lag->max_lag_deg, 0.0);
  EXPECT_EQ(fast.gimbal_lag->frames_over, 0);
  // Without a limit, nothing to say.
  EXPECT_FALSE(
      AnalyzeFeasibility(Load(text, {"camera.gimbal.max_rate_deg_s=0"}), false).gimbal_lag);
  EXPECT_FALSE(AnalyzeFeasibility(Load(kOverflight), false).gimbal_lag);
}

TEST(Feasibility, OptionsAreChecked) {
  FeasibilityOptions o;
  EXPECT_EQ(o.Check(), "");
  o.min_px_per_cell = 0.0;
  EXPECT_THAT(o.Check(), HasSubstr("min_px_per_cell"));
  o = FeasibilityOptions{};
  o.floor_px_per_cell = 4.0;
  EXPECT_THAT(o.Check(), HasSubstr("floor_px_per_cell"));
  o = FeasibilityOptions{};
  o.min_goi_frames = 1;
  EXPECT_THAT(o.Check(), HasSubstr("min_goi_frames"));
  EXPECT_THROW(AnalyzeFeasibility(Load(kOverflight), false, o), scenes::InputError);
}

}  // namespace
}  // namespace geoloc::harness
