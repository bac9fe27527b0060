#include "geoloc/renderer/frame_setup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

TEST(FrameSetup, SidecarCarriesPoseIntrinsicsAndTagPixels) {
  const scenes::Scenario s = Bundled();
  const EmbreeFrameRenderer r(s, 2);
  // Frame 100: t = 25 s, the UAV at north -14 m.
  const RenderedFrame frame = r.Render(100);
  const nlohmann::json j = r.Sidecar(frame, {{"image", "frame_000100.png"}});
  EXPECT_EQ(j["frame"], 100);
  EXPECT_DOUBLE_EQ(j["time_s"].get<double>(), 25.0);
  EXPECT_EQ(j["files"]["image"], "frame_000100.png");
  EXPECT_NEAR(j["pose"]["p_in_nav_m"][0].get<double>(), -100 + 3.44 * 25, 1e-9);
  EXPECT_NEAR(j["pose"]["p_in_nav_m"][2].get<double>(), -45.0, 1e-9);
  EXPECT_EQ(j["intrinsics"]["width_px"], 160);
  EXPECT_DOUBLE_EQ(j["intrinsics"]["distortion"]["k1"].get<double>(), -0.05);
  ASSERT_EQ(j["tags"].size(), 4u);
  EXPECT_EQ(j["tags"][0]["role"], "goi");
  EXPECT_EQ(j["tags"][1]["role"], "target");
  EXPECT_EQ(j["tags"][3]["family"], "tag25h9");
  for (const auto& tag : j["tags"]) {
    const TagProjection p =
        ProjectTag(r.camera_model(), frame.nav_from_camera, r.mesh().tags[tag["index"].get<int>()]);
    EXPECT_EQ(tag["in_view"].get<bool>(), p.in_view);
    if (p.centre.in_front) {
      EXPECT_DOUBLE_EQ(tag["centre_px"][0].get<double>(), p.centre.px.x());
      EXPECT_DOUBLE_EQ(tag["centre_px"][1].get<double>(), p.centre.px.y());
    } else {
      EXPECT_TRUE(tag["centre_px"].is_null());
    }
    ASSERT_EQ(tag["corners_px"].size(), 4u);
  }
  // Some frame of the flight has the GOI tag in view, and then the mask shows it.
  bool seen = false;
  for (int k = 0; k < scenes::FrameCount(s) && !seen; k += 8) {
    const geometry::Rigid3d pose = r.setup().FramePose(k);
    const TagProjection p = ProjectTag(r.camera_model(), pose, r.mesh().tags[0]);
    if (!p.in_view) continue;
    seen = true;
    const RenderedFrame f = r.Render(k);
    const int u = static_cast<int>(std::lround(p.centre.px.x()));
    const int v = static_cast<int>(std::lround(p.centre.px.y()));
    EXPECT_EQ(f.films.at(0).Tag(u, v), 0) << "frame " << k;
    EXPECT_NEAR(f.films.at(0).Depth(u, v), pose.InverseApply(r.mesh().tags[0].centre_in_nav).z(),
                0.3);  // the central sample is up to 0.5 px from the projected centre
  }
  EXPECT_TRUE(seen);
}

TEST(FrameSetup, MotionBlurSpreadsTheSamplesAlongTheTrack) {
  const scenes::Scenario s = Bundled({"render.motion_blur=true", "render.exposure_time_s=0.1"});
  const std::vector<geometry::Rigid3d> poses = FrameSetup(s).SamplePoses(70);  // the crate ahead
  ASSERT_EQ(poses.size(), 4u);
  double lo = 1e9, hi = -1e9;
  for (const geometry::Rigid3d& p : poses) {
    lo = std::min(lo, p.translation.x());
    hi = std::max(hi, p.translation.x());
  }
  // Four time slots over 0.1 s at 3.44 m/s: centres span 3/4 of 0.344 m.
  EXPECT_NEAR(hi - lo, 0.75 * 0.344, 1e-9);
  const EmbreeFrameRenderer blurred(s, 2);
  const EmbreeFrameRenderer sharp(Bundled(), 2);
  EXPECT_NE(blurred.Render(100).image.pixels, sharp.Render(100).image.pixels);
}

// A rate-limited gimbal: every pose the renderer draws (frames and motion
// blur samples) is the truth camera through GimbalTrack's angles, which
// lag the command (camera.gimbal.max_rate_deg_s; scenes/camera_pose.h).
TEST(FrameSetup, ARateLimitedGimbalsPosesAreItsTrackNotItsCommand) {
  const scenes::Scenario s = scenes::LoadScenario(
      Source("scenes/tags/gimbal_tags.yaml"),
      {"camera.width_px=160", "camera.height_px=120", "camera.gimbal.max_rate_deg_s=3",
       "render.motion_blur=true", "render.exposure_time_s=0.1"});
  const FrameSetup setup(s);
  const scenes::GimbalTrack track(s);
  const scenes::Trajectory trajectory(s.flight);
  double max_lag = 0.0;
  for (const int k : {0, 40, 80, 100}) {
    const scenes::TruthPose pose = trajectory.At(scenes::FrameTime(s, k));
    const geometry::Rigid3d expected =
        scenes::NavFromCamera(pose, scenes::BodyFromGimbal(track.At(pose)));
    EXPECT_EQ(setup.FramePose(k).rotation, expected.rotation) << k;
    const Eigen::Matrix3d commanded =
        scenes::NavFromCamera(pose, scenes::BodyFromGimbal(scenes::CommandedGimbalAngles(s, pose)))
            .rotation;
    max_lag = std::max(max_lag, (commanded - expected.rotation).norm());
    // Each motion-blur sample is the track at its own time slot of the
    // exposure, ((j + 0.5) / spp - 0.5) T about the frame (in some order).
    const double t = scenes::FrameTime(s, k);
    for (const geometry::Rigid3d& p : setup.SamplePoses(k)) {
      bool matched = false;
      for (int j = 0; j < s.render.spp && !matched; ++j) {
        const double ts = t + ((j + 0.5) / s.render.spp - 0.5) * s.render.exposure_time_s;
        const scenes::TruthPose at = trajectory.At(ts);
        matched =
            p.rotation == scenes::NavFromCamera(at, scenes::BodyFromGimbal(track.At(at))).rotation;
      }
      EXPECT_TRUE(matched) << k;
    }
  }
  EXPECT_GT(max_lag, 0.1);  // the limit shows: the track is not the command
}

}  // namespace
}  // namespace geoloc::renderer
