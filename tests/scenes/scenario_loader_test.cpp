#include "geoloc/scenes/scenario_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using test::Edited;
using test::ErrorOf;
using test::ErrorOfFile;
using test::kMinimal;
using test::PaperFile;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;

TEST(ScenarioLoader, LoadsThePaperOverflight) {
  const std::string path = PaperFile("overflight.yaml");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.name, "paper-overflight");
  EXPECT_EQ(s.maneuver, Maneuver::kOverflight);
  EXPECT_DOUBLE_EQ(s.geodetic_origin.latitude_deg, 1.2966);
  EXPECT_DOUBLE_EQ(s.geodetic_origin.longitude_deg, 103.7764);
  EXPECT_DOUBLE_EQ(s.geodetic_origin.height_m, 10.0);
  EXPECT_EQ(s.camera.mount, CameraMountKind::kForward);
  EXPECT_DOUBLE_EQ(s.camera.depression_deg, 45.0);
  EXPECT_DOUBLE_EQ(s.camera.frame_rate_hz, 4.0);
  const CameraIntrinsics& k = s.camera.intrinsics;
  EXPECT_EQ(k.width_px, 1024);
  EXPECT_EQ(k.height_px, 1024);
  EXPECT_DOUBLE_EQ(k.fx_px, 512.0 / std::tan(15.0 * kPi / 180.0));
  EXPECT_DOUBLE_EQ(k.fy_px, k.fx_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 511.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 511.5);
  EXPECT_TRUE(k.distortion.IsZero());
  EXPECT_EQ(s.flight.path, PathKind::kLine);
  EXPECT_DOUBLE_EQ(s.flight.altitude_m, 45.0);
  EXPECT_DOUBLE_EQ(s.flight.speed_mps, 3.44);
  EXPECT_DOUBLE_EQ(s.flight.line.start_north_m, -100.0);
  EXPECT_DOUBLE_EQ(s.flight.line.start_east_m, 0.0);
  EXPECT_DOUBLE_EQ(s.flight.line.heading_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.flight.line.length_m, 115.0);
  EXPECT_DOUBLE_EQ(s.sensors.gps_rate_hz, 4.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_horizontal_m, 0.6);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_baro_m, 1.5);
  EXPECT_DOUBLE_EQ(s.sensors.yaw_bias_deg, 30.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_yaw_deg, 5.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_pitch_deg, 5.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_roll_deg, 5.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_px, 1.0);
  EXPECT_EQ(s.goi.p_in_nav, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(s.target.p_in_nav, Eigen::Vector3d(58, 5, 0));
  EXPECT_DOUBLE_EQ(s.target.shot_time_s, 31.98);
  EXPECT_EQ(s.estimator.linearization, WlsLinearization::kPaperSingle);
  EXPECT_EQ(s.estimator.l1, 0);
  EXPECT_EQ(s.estimator.rectification, OverflightRectification::kMountOnly);
  EXPECT_EQ(s.estimator.max_wls_iterations, 50);  // the default
  EXPECT_EQ(s.Check(), "");
}

TEST(ScenarioLoader, LoadsThePaperLoiter) {
  const Scenario s = LoadScenario(PaperFile("loiter.yaml"));
  EXPECT_EQ(s.name, "paper-loiter");
  EXPECT_EQ(s.maneuver, Maneuver::kLoiter);
  EXPECT_EQ(s.camera.mount, CameraMountKind::kSide);
  EXPECT_DOUBLE_EQ(s.camera.depression_deg, 45.0);
  EXPECT_EQ(s.camera.intrinsics.width_px, 1024);
  EXPECT_EQ(s.flight.path, PathKind::kArc);
  EXPECT_DOUBLE_EQ(s.flight.arc.center_north_m, 0.0);
  EXPECT_DOUBLE_EQ(s.flight.arc.center_east_m, 0.0);
  EXPECT_DOUBLE_EQ(s.flight.arc.radius_m, 73.0);
  EXPECT_DOUBLE_EQ(s.flight.arc.start_angle_deg, 270.0);
  EXPECT_DOUBLE_EQ(s.flight.arc.sweep_deg, 270.0);
  EXPECT_EQ(s.flight.arc.direction, ArcDirection::kClockwise);
  EXPECT_EQ(s.target.p_in_nav, Eigen::Vector3d(-26, 3, 0));
  EXPECT_DOUBLE_EQ(s.target.shot_time_s, 100.0);
  EXPECT_EQ(s.estimator.l2, 0);
  EXPECT_DOUBLE_EQ(s.estimator.fixed_point_tolerance_deg, 0.001);
  EXPECT_EQ(s.estimator.fixed_point_max_iterations, 30);
  EXPECT_DOUBLE_EQ(s.estimator.initial_yaw_bias_deg, 0.0);
}

TEST(ScenarioLoader, MinimalFileTakesTheDefaults) {
  const Scenario s = LoadScenarioFromString(kMinimal, "x.yaml");
  EXPECT_EQ(s.source_path, "");
  EXPECT_EQ(s.name, "");
  EXPECT_DOUBLE_EQ(s.camera.depression_deg, CameraSpec().depression_deg);
  EXPECT_DOUBLE_EQ(s.flight.altitude_m, FlightSpec().altitude_m);
  EXPECT_DOUBLE_EQ(s.flight.line.length_m, 100.0);
  EXPECT_DOUBLE_EQ(s.sensors.sigma_px, SensorSpec().sigma_px);
  EXPECT_EQ(s.target.p_in_nav, Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(s.estimator.fixed_point_max_iterations, EstimatorSpec().fixed_point_max_iterations);
}

// render.region: absent is kDefault (each command picks), else as written,
// from the file or --set.
TEST(ScenarioLoader, RenderRegionIsReadAndDefaultsToTheCommandsChoice) {
  EXPECT_EQ(LoadScenarioFromString(kMinimal, "x.yaml").render.region, RenderRegion::kDefault);
  EXPECT_EQ(LoadScenarioFromString(std::string(kMinimal) + "render: {region: tags}\n", "x.yaml")
                .render.region,
            RenderRegion::kTags);
  EXPECT_EQ(LoadScenarioFromString(kMinimal, "x.yaml", {"render.region=full"}).render.region,
            RenderRegion::kFull);
  EXPECT_STREQ(RenderRegionName(RenderRegion::kTags), "tags");
}

TEST(ScenarioLoader, TheExampleOfTheFormatDocLoads) {
  const Scenario s = LoadScenarioFromString(
      "maneuver: loiter\n"
      "camera: {mount: side, width_px: 1024, height_px: 1024, fov_deg: 30}\n"
      "flight:\n"
      "  path: arc\n"
      "  arc: {radius_m: 73, start_angle_deg: 270, sweep_deg: 270, direction: clockwise}\n"
      "goi: {}\n"
      "target: {north_m: -26, east_m: 3, shot_time_s: 100}\n",
      "doc.yaml");
  EXPECT_EQ(s.maneuver, Maneuver::kLoiter);
  EXPECT_EQ(s.goi.p_in_nav, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(s.flight.arc.radius_m, 73.0);
}

TEST(ScenarioLoader, ExplicitIntrinsicsAndDistortion) {
  const Scenario s =
      LoadScenarioFromString(Edited("  fov_deg: 60\n",
                                    "  fx_px: 500\n  fy_px: 505.5\n  cx_px: 320\n  cy_px: 241\n"
                                    "  distortion: {k1: -0.2, p2: 0.001}\n"),
                             "x.yaml");
  const CameraIntrinsics& k = s.camera.intrinsics;
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 480);
  EXPECT_DOUBLE_EQ(k.fx_px, 500.0);
  EXPECT_DOUBLE_EQ(k.fy_px, 505.5);
  EXPECT_DOUBLE_EQ(k.cx_px, 320.0);
  EXPECT_DOUBLE_EQ(k.cy_px, 241.0);
  EXPECT_DOUBLE_EQ(k.distortion.k1, -0.2);
  EXPECT_DOUBLE_EQ(k.distortion.k2, 0.0);
  EXPECT_DOUBLE_EQ(k.distortion.p2, 0.001);
}

TEST(ScenarioLoader, VerticalFieldOfView) {
  const Scenario s = LoadScenarioFromString(
      Edited("  fov_deg: 60\n", "  fov_deg: 60\n  fov_axis: vertical\n"), "x.yaml");
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.fy_px, 240.0 / std::tan(30.0 * kPi / 180.0));
}

TEST(ScenarioLoader, FocalLengthFormsAreExclusive) {
  EXPECT_THAT(ErrorOf(Edited("  fov_deg: 60\n", "  fov_deg: 60\n  fx_px: 500\n")),
              AllOf(StartsWith("x.yaml:7: camera: give either fov_deg"),
                    HasSubstr("not both (found fov_deg and fx_px)")));
  EXPECT_THAT(ErrorOf(Edited("  fov_deg: 60\n", "  fx_px: 500\n  fy_px: 500\n")),
              StartsWith("x.yaml:6: camera: missing cx_px, cy_px; the explicit form needs all of"));
  EXPECT_THAT(ErrorOf(Edited("  fov_deg: 60\n", "")),
              StartsWith("x.yaml:2: camera: no focal length; give fov_deg"));
  EXPECT_THAT(
      ErrorOf(Edited("  fov_deg: 60\n",
                     "  fx_px: 5\n  fy_px: 5\n  cx_px: 5\n  cy_px: 5\n  fov_axis: vertical\n")),
      StartsWith("x.yaml:10: camera.fov_axis is only used with fov_deg"));
  EXPECT_EQ(ErrorOf(Edited("  fov_deg: 60\n", "  fov_deg: 180\n")),
            "x.yaml:6: camera.fov_deg must be in (0, 180) degrees (got 180)");
}

TEST(ScenarioLoader, PathBlockMustMatchThePath) {
  EXPECT_THAT(ErrorOf(Edited("  path: line\n", "  path: line\n  arc: {radius_m: 5}\n")),
              StartsWith("x.yaml:9: flight.arc is only allowed when flight.path is arc"));
  EXPECT_THAT(ErrorOf(Edited("  path: line\n", "  path: arc\n")),
              StartsWith("x.yaml:9: flight.line is only allowed when flight.path is line"));
  EXPECT_EQ(ErrorOf(Edited("  path: line\n  line:\n    length_m: 100\n", "  path: arc\n")),
            "x.yaml:7: missing required key 'arc' in 'flight' (flight.path is arc)");
  const Scenario arc = LoadScenarioFromString(
      Edited("  path: line\n  line:\n    length_m: 100\n",
             "  path: arc\n  arc: {radius_m: 50, sweep_deg: 90, direction: counterclockwise}\n"),
      "x.yaml");
  EXPECT_EQ(arc.flight.path, PathKind::kArc);
  EXPECT_DOUBLE_EQ(arc.flight.arc.radius_m, 50.0);
  EXPECT_EQ(arc.flight.arc.direction, ArcDirection::kCounterClockwise);
}

TEST(ScenarioLoader, CheckFailuresNameTheFile) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "  \n", {"flight.speed_mps=-1"}),
            "x.yaml: flight.speed_mps must be in (0, 300] m/s (got -1); a UAV's ground speed");
  EXPECT_EQ(ErrorOf(Edited("  path: line\n", "  path: line\n  speed_mps: -1\n")),
            "x.yaml: flight.speed_mps must be in (0, 300] m/s (got -1); a UAV's ground speed");
  EXPECT_THAT(ErrorOf(Edited("  shot_time_s: 5\n", "  shot_time_s: 40\n")),
              StartsWith("x.yaml: target.shot_time_s must be within the flight, [0, 29.06976744] "
                         "s (got 40)"));
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors: {sigma_px: -0.5}\n"),
            "x.yaml: sensors.sigma_px must be >= 0 (got -0.5)");
  EXPECT_EQ(ErrorOf(Edited("  width_px: 640\n", "  width_px: 0\n")).substr(0, 40),
            "x.yaml: camera.width_px must be > 0 (got");
}

TEST(ScenarioLoader, FileAndDocumentErrors) {
  const std::string missing = "/nonexistent/geoloc/none.yaml";
  EXPECT_THAT(ErrorOfFile(missing, {}), StartsWith(missing + ": cannot read the scenario file"));
  EXPECT_EQ(ErrorOf(""),
            "x.yaml: expected a map of scenario keys at top level, got an empty value");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"),
            "x.yaml:1: expected a map of scenario keys at top level, got a list");
}

TEST(ScenarioCheck, CodeBuiltScenario) {
  Scenario s;
  s.camera.intrinsics = CameraIntrinsics::FromFieldOfView(640, 480, 60.0, true);
  s.target.shot_time_s = 1.0;
  ASSERT_EQ(s.Check(), "");

  Scenario bad = s;
  bad.camera.depression_deg = 90.0;
  EXPECT_EQ(bad.Check(), "camera.depression_deg must be in [0, 90) degrees (got 90)");
  bad = s;
  bad.camera.frame_rate_hz = 0.0;
  EXPECT_EQ(bad.Check(),
            "camera.frame_rate_hz must be in (0, 1000] Hz (got 0); a camera's frame rate");
  bad = s;
  bad.sensors.gps_rate_hz = std::nan("");
  EXPECT_EQ(bad.Check(),
            "sensors.gps_rate_hz must be in (0, 1000] Hz (got nan); a GPS receiver's output rate");
  bad = s;
  bad.flight.line.length_m = 0.0;
  EXPECT_EQ(bad.Check(),
            "flight.line.length_m must be in (0, 100000] m (got 0); one pass of a study flight");
  bad = s;
  bad.estimator.l1 = -1;
  EXPECT_EQ(bad.Check(), "estimator.l1 must be >= 0 (got -1)");
  bad = s;
  bad.estimator.fixed_point_max_iterations = 0;
  EXPECT_EQ(bad.Check(), "estimator.fixed_point_max_iterations must be >= 1 (got 0)");
  bad = s;
  bad.estimator.wls_step_tolerance_deg = 0.0;
  EXPECT_EQ(bad.Check(), "estimator.wls_step_tolerance_deg must be > 0 (got 0)");
  bad = s;
  bad.target.shot_time_s = -0.1;
  EXPECT_THAT(bad.Check(), StartsWith("target.shot_time_s must be within the flight"));

  Scenario arc = s;
  arc.flight.path = PathKind::kArc;
  arc.flight.line.length_m = -1.0;  // the unused path is not checked
  EXPECT_EQ(arc.Check(), "");
  arc.flight.arc.sweep_deg = 1441.0;
  EXPECT_EQ(arc.Check(), "flight.arc.sweep_deg must be in (0, 1440] degrees (got 1441)");
  arc.flight.arc.sweep_deg = 0.0;
  EXPECT_EQ(arc.Check(), "flight.arc.sweep_deg must be in (0, 1440] degrees (got 0)");
  arc.flight.arc.sweep_deg = 90.0;
  arc.flight.arc.radius_m = 0.0;
  EXPECT_EQ(arc.Check(), "flight.arc.radius_m must be in (0, 100000] m (got 0); a loiter radius");
  arc.flight.arc.radius_m = 10.0;  // 15.7 m of arc at 3.44 m/s: 4.57 s
  arc.target.shot_time_s = 4.5;
  EXPECT_EQ(arc.Check(), "");
  arc.target.shot_time_s = 4.6;
  EXPECT_THAT(arc.Check(), StartsWith("target.shot_time_s must be within the flight"));
}

TEST(ScenarioLoader, TheBundledRenderedScenarioLoads) {
  const Scenario s =
      LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml");
  EXPECT_TRUE(s.has_world);
  EXPECT_TRUE(s.has_render);
  ASSERT_EQ(s.world.tags.size(), 4u);
  EXPECT_EQ(s.world.tags[0].role, TagRole::kGoi);
  EXPECT_EQ(s.world.tags[3].family, "tag25h9");
  EXPECT_DOUBLE_EQ(s.world.tags[1].yaw_deg, 15.0);
  ASSERT_EQ(s.world.models.size(), 1u);
  EXPECT_EQ(s.world.ground.texture, "../../assets/ground_clutter.png");
  EXPECT_EQ(s.render.spp, 4);
  EXPECT_DOUBLE_EQ(s.render.noise.electrons_at_white, 20000.0);
  EXPECT_TRUE(s.render.depth_exr);
  // The paper files have neither block.
  const Scenario paper = LoadScenario(PaperFile("overflight.yaml"));
  EXPECT_FALSE(paper.has_world);
  EXPECT_FALSE(paper.has_render);
}

TEST(ScenarioLoader, WorldAndRenderKeysAreChecked) {
  const std::string world = std::string(kMinimal) + "world:\n  tags:\n";  // line 15, 16
  EXPECT_EQ(ErrorOf(world + "    - {id: 1, size_m: 0}\n"),
            "x.yaml: world.tags[0].size_m must be > 0 (got 0)");
  EXPECT_EQ(ErrorOf(world + "    - {id: 1, size_m: -2}\n"),
            "x.yaml: world.tags[0].size_m must be > 0 (got -2)");
  EXPECT_THAT(ErrorOf(world + "    - {id: 1}\n"),
              HasSubstr("missing required key 'size_m' in 'world.tags[0]'"));
  EXPECT_THAT(ErrorOf(world + "    - {id: 1, size_m: 1, sise: 2}\n"),
              StartsWith("x.yaml:17: unknown key 'sise' in 'world.tags[0]'"));
  EXPECT_THAT(
      ErrorOf(world + "    - {id: 1, size_m: 1, role: boss}\n"),
      HasSubstr("world.tags[0].role: unknown value 'boss' (allowed: goi, target, clutter)"));
  EXPECT_THAT(
      ErrorOf(world + "    - {id: 1, size_m: 1, role: goi, north_m: 3}\n"),
      HasSubstr("world.tags[0] has role goi but its centre (3, 0, 0) is not goi (0, 0, 0)"));
  EXPECT_EQ(ErrorOf(world + "    - {id: 1, size_m: 1, role: goi}\n"), "");
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "world: {tags: 3}\n"),
              HasSubstr("world.tags: expected a list of maps, got '3'"));
  EXPECT_THAT(
      ErrorOf(std::string(kMinimal) + "world: {ground: {kind: gltf}}\n"),
      HasSubstr("missing required key 'gltf' in 'world.ground' (world.ground.kind is gltf)"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "world: {models: [{north_m: 1}]}\n"),
              HasSubstr("missing required key 'gltf' in 'world.models[0]'"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "render: {spp: 3}\n"),
              HasSubstr("render.spp must be a square number"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "render: {shadows: maybe}\n"),
              HasSubstr("render.shadows: expected true or false, got 'maybe'"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "render: {motion_blur: true}\n"),
              HasSubstr("render.motion_blur needs render.exposure_time_s > 0"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "render: {output: cmyk}\n"),
              HasSubstr("render.output: unknown value 'cmyk' (allowed: grey, rgb)"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "render: {region: windows}\n"),
              HasSubstr("render.region: unknown value 'windows' (allowed: full, tags)"));
  EXPECT_THAT(ErrorOf(kMinimal, {"render.noise.read_noise_e=3"}),
              HasSubstr("render.noise.read_noise_e needs render.noise.electrons_at_white > 0"));
  EXPECT_THAT(
      ErrorOf(Edited("  fov_deg: 60\n", "  fx_px: 0\n  fy_px: 500\n  cx_px: 1\n  cy_px: 1\n")),
      HasSubstr("x.yaml: camera.fx_px must be finite and > 0 (got 0)"));
}

}  // namespace
}  // namespace geoloc::scenes
