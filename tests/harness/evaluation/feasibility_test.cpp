// scenario check's analysis (harness/feasibility.h) against views computed
// by hand: the frames a forward camera sees the GOI from the pinhole's
// vertical field of view, a tag's size f x size / range, the paper's stereo
// pairs counted over exact baselines, and the three failures of issue 16.
#include "geoloc/harness/evaluation/feasibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/terrain.h"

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
  ProvideImagingModule(&LinkedImagingModule());  // scenes/tags/terrain_tags.yaml's heightmap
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

// A heightmap ridge across the track, up(north) = max(0, H (1 - |north -
// ridge| / 10)), 1 m between samples and its kinks on rows (held exactly),
// level ground elsewhere at down 0.
scenes::Terrain Ridge(double ridge_north_m, double height_m) {
  scenes::HeightGrid g;
  g.rows = 241;  // north 120 .. -120
  g.cols = 21;   // east -10 .. 10
  g.resolution_m = 1.0;
  for (int r = 0; r < g.rows; ++r) {
    const double up = std::max(0.0, height_m * (1.0 - std::abs(g.NorthOf(r) - ridge_north_m) / 10));
    for (int c = 0; c < g.cols; ++c) g.down_m.push_back(-up);
  }
  return scenes::Terrain::FromGrid(std::move(g));
}

// The camera 45 m up at north n sees a ground point at north g over a ridge
// of height H at north n_r (n < n_r < g) when the sight line clears the
// peak, H <= 45 (n_r - g) / (n - g): hidden iff n < g + 45 (n_r - g) / H.
double HiddenSouthOf(double g, double ridge_north_m, double height_m) {
  return g + 45.0 * (ridge_north_m - g) / height_m;
}

TEST(Feasibility, ARidgeHidesTheGoiInTheFramesTheClosedFormSays) {
  const scenes::Scenario s = Load(WithTags("1.5", "1.5"));
  const scenes::Terrain ridge = Ridge(-20.0, 15.0);
  const FeasibilityReport r = AnalyzeFeasibility(s, true, {}, &ridge);
  const double hidden_south_of = HiddenSouthOf(0.0, -20.0, 15.0);  // -60
  int in_view = 0, hidden = 0, first = -1, first_hidden = -1, usable = 0;
  for (int k = 0; k < r.frame_count; ++k) {
    const double n = -100.0 + k;
    if (!GoiInViewByHand(n)) continue;
    if (n < hidden_south_of) {
      if (hidden++ == 0) first_hidden = k;
      continue;
    }
    if (in_view++ == 0) first = k;
    // The tag gives a bearing when its four corners (north +-0.75 m: the
    // image row of a forward camera depends on north alone) are in the
    // image and clear of the ridge, the nearest corner (north -0.75)
    // binding; it is over 12 px (1.5 m at under 81 m) in every such frame.
    usable += GoiInViewByHand(n - 0.75) && GoiInViewByHand(n + 0.75) &&
              n >= HiddenSouthOf(-0.75, -20.0, 15.0);
  }
  ASSERT_GT(hidden, 3);
  ASSERT_GT(in_view, 10);
  EXPECT_EQ(r.goi.frames_hidden, hidden);
  EXPECT_EQ(r.goi.frames_in_view, in_view);
  EXPECT_EQ(r.goi.first_frame, first);
  EXPECT_EQ(r.goi.first_hidden_frame, first_hidden);
  // The ridge's peak, H - 45 n_r / n above the line from the first hidden frame.
  const double n0 = -100.0 + first_hidden;
  EXPECT_NEAR(r.goi.first_obstruction.ground_in_nav.x(), -20.0, 1e-9);
  EXPECT_NEAR(r.goi.first_obstruction.above_sight_m, 15.0 - 45.0 * 20.0 / -n0, 1e-9);
  // The GOI's tag is hidden alike (its centre is the GOI's) and gives the bearings.
  EXPECT_EQ(r.tags[0].frames_hidden, hidden);
  EXPECT_EQ(r.tags[0].frames_in_view, in_view);
  EXPECT_EQ(r.goi_bearings, usable);
  // Feasible, with a warning that says so; the table has the column.
  EXPECT_TRUE(r.Feasible()) << FormatFeasibility(r);
  bool warned = false;
  for (const FeasibilityWarning& w : r.warnings) {
    if (w.subject != "goi") continue;
    warned = true;
    EXPECT_FALSE(w.fatal);
    EXPECT_THAT(w.message, HasSubstr("the GOI is in view in " + std::to_string(in_view) +
                                     " frames, hidden by terrain in " + std::to_string(hidden)));
    EXPECT_THAT(w.message, HasSubstr("at north -20.0 m, east 0.0 m"));
  }
  EXPECT_TRUE(warned) << FormatFeasibility(r);
  EXPECT_THAT(FormatFeasibility(r), HasSubstr("in view  hidden"));
  // The synthetic mode measures the points through it (its source projects
  // only); the tags' rows still count the hidden frames.
  const FeasibilityReport synthetic = AnalyzeFeasibility(s, false, {}, &ridge);
  const FeasibilityReport bare = AnalyzeFeasibility(s, false, {}, nullptr);
  EXPECT_EQ(synthetic.goi.frames_hidden, 0);
  EXPECT_EQ(synthetic.goi.frames_in_view, bare.goi.frames_in_view);
  EXPECT_EQ(synthetic.goi_bearings, bare.goi_bearings);
  EXPECT_EQ(synthetic.tags[0].frames_hidden, hidden);
}

TEST(Feasibility, AGoiHiddenInEveryFrameIsAnErrorThatSaysWhereTheGroundRises) {
  // 32 m high: hidden south of north -28.1, past the last frame that sees the GOI.
  const scenes::Terrain ridge = Ridge(-20.0, 32.0);
  const FeasibilityReport r = AnalyzeFeasibility(Load(WithTags("1.5", "1.5")), true, {}, &ridge);
  EXPECT_EQ(r.goi.frames_in_view, 0);
  ASSERT_GT(r.goi.frames_hidden, 10);
  ASSERT_FALSE(r.Feasible());
  EXPECT_EQ(r.warnings.front().subject, "goi");
  EXPECT_TRUE(r.warnings.front().fatal);
  EXPECT_THAT(r.warnings.front().message,
              HasSubstr("the GOI is in view in 0 frames, hidden by terrain in " +
                        std::to_string(r.goi.frames_hidden) +
                        ": the ground rises between the camera and the GOI (first at frame " +
                        std::to_string(r.goi.first_hidden_frame)));
  EXPECT_THAT(r.warnings.front().message, HasSubstr("fly higher (flight.altitude_m)"));
  // A ridge in front of the target (north 58) at the shot frame (t = 28 s,
  // the camera at north 12): from there the target is hidden; the message
  // says so and where it is seen.
  const scenes::Terrain before_target = Ridge(40.0, 20.0);
  const FeasibilityReport t =
      AnalyzeFeasibility(Load(WithTags("1.5", "1.5")), true, {}, &before_target);
  EXPECT_GT(t.target.frames_hidden, 0);
  bool said = false;
  for (const FeasibilityWarning& w : t.warnings) {
    if (w.subject == "target" && w.fatal) {
      said = true;
      EXPECT_THAT(w.message, HasSubstr("hidden by terrain")) << w.message;
    }
  }
  EXPECT_TRUE(said) << FormatFeasibility(t);
}

TEST(Feasibility, PlanesChangeNothingAndACameraUnderATiltedPlaneSeesNothing) {
  for (const bool rendered : {false, true}) {
    const scenes::Scenario s = Load(WithTags("1.5", "1.5"));
    const std::string bare = FormatFeasibility(AnalyzeFeasibility(s, rendered, {}, nullptr));
    scenes::GroundSpec plane;
    const scenes::Terrain flat = scenes::Terrain::FromGround(plane);
    EXPECT_EQ(FormatFeasibility(AnalyzeFeasibility(s, rendered, {}, &flat)), bare);
    // The scenario's own loader path (ScenarioTerrain: nothing for a plane).
    EXPECT_EQ(FormatFeasibility(AnalyzeFeasibility(s, rendered)), bare);
    // A gentle slope falling to the north, through the GOI: the target (at
    // down 0, north 58) stands 3 m above it, the camera far above.
    scenes::GroundSpec gentle;
    gentle.kind = scenes::GroundKind::kTiltedPlane;
    gentle.slope_deg = 3.0;
    gentle.aspect_deg = 0.0;
    const scenes::Terrain slope = scenes::Terrain::FromGround(gentle);
    const FeasibilityReport g = AnalyzeFeasibility(s, rendered, {}, &slope);
    EXPECT_EQ(g.goi.frames_hidden + g.target.frames_hidden, 0);
    EXPECT_EQ(g.tags[0].frames_hidden + g.tags[1].frames_hidden, 0);
  }
  // Down = 0.9 north: the plane passes through the GOI and rises above the
  // 45 m flight south of north -50, where the camera is underground.
  scenes::GroundSpec steep;
  steep.kind = scenes::GroundKind::kTiltedPlane;
  steep.slope_deg = std::atan(0.9) * 180.0 / kPi;
  steep.aspect_deg = 0.0;
  const scenes::Terrain under = scenes::Terrain::FromGround(steep);
  const FeasibilityReport r = AnalyzeFeasibility(Load(kOverflight), true, {}, &under);
  int hidden = 0, in_view = 0;
  for (int k = 0; k < r.frame_count; ++k) {
    const double n = -100.0 + k;
    if (GoiInViewByHand(n)) (n < -50.0 ? hidden : in_view) += 1;
  }
  ASSERT_GT(hidden, 5);
  EXPECT_EQ(r.goi.frames_hidden, hidden);
  EXPECT_EQ(r.goi.frames_in_view, in_view);
}

}  // namespace
}  // namespace geoloc::harness
