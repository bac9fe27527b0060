// The checked-YAML engine (scenes/src/checked_yaml.h) on scenario documents:
// unknown, duplicate and missing keys, wrong types and values, syntax errors,
// and --set overrides, each message with the file and line or the override.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "geoloc/scenes/scenario_loader.h"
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
using ::testing::Not;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;

TEST(CheckedYaml, UnknownKeyNamesFileLineAndKey) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "geoloc_scenes_unknown_key_test.yaml").string();
  {
    std::ofstream out(path);
    out << Edited("  height_px: 480\n", "  height_px: 480\n  widht_px: 640\n");
  }
  const std::string error = ErrorOfFile(path, {});
  std::remove(path.c_str());
  EXPECT_EQ(
      error,
      path +
          ":6: unknown key 'widht_px' in 'camera' (known: mount, depression_deg, "
          "frame_rate_hz, width_px, height_px, fov_deg, fov_axis, fx_px, fy_px, "
          "cx_px, cy_px, distortion, azimuth_deg, roll_deg, gimbal) (did you mean 'width_px'?)");
}

TEST(CheckedYaml, UnknownKeysAnywhere) {
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "sensors:\n  sigma_pxx: 1\n"),
              AllOf(StartsWith("x.yaml:16: unknown key 'sigma_pxx' in 'sensors' (known: "),
                    HasSubstr("did you mean 'sigma_px'?")));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "sensor:\n  sigma_px: 1\n"),
              AllOf(StartsWith("x.yaml:15: unknown key 'sensor' at top level"),
                    HasSubstr("did you mean 'sensors'?")));
  EXPECT_THAT(ErrorOf(Edited("  fov_deg: 60\n", "  fov_deg: 60\n  distortion: {k4: 0}\n")),
              StartsWith("x.yaml:7: unknown key 'k4' in 'camera.distortion' (known: k1, k2, p1, "
                         "p2, k3)"));
  // Nothing like a known key: no suggestion.
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "zzzzzzzzzzzz: 1\n"),
              AllOf(HasSubstr("unknown key 'zzzzzzzzzzzz'"), Not(HasSubstr("did you mean"))));
}

TEST(CheckedYaml, DuplicateKey) {
  EXPECT_EQ(ErrorOf(Edited("  width_px: 640\n", "  width_px: 640\n  width_px: 320\n")),
            "x.yaml:5: duplicate key 'width_px' in 'camera' (first at line 4)");
}

TEST(CheckedYaml, WrongType) {
  EXPECT_EQ(ErrorOf(Edited("  width_px: 640\n", "  width_px: abc\n")),
            "x.yaml:4: camera.width_px: expected an integer, got 'abc'");
  EXPECT_EQ(ErrorOf(Edited("  width_px: 640\n", "  width_px: 640.5\n")),
            "x.yaml:4: camera.width_px: expected an integer, got '640.5'");
  EXPECT_EQ(ErrorOf(Edited("    length_m: 100\n", "    length_m: [1, 2]\n")),
            "x.yaml:10: flight.line.length_m: expected a number, got a list");
  EXPECT_EQ(ErrorOf(Edited("  shot_time_s: 5\n", "  shot_time_s: soon\n")),
            "x.yaml:14: target.shot_time_s: expected a number, got 'soon'");
  EXPECT_EQ(ErrorOf(Edited("goi: {north_m: 0, east_m: 0}\n", "goi: 3\n")),
            "x.yaml:11: goi: expected a map of keys, got '3'");
}

TEST(CheckedYaml, SyntaxErrorNamesTheLineAndColumn) {
  EXPECT_THAT(ErrorOf(Edited("  width_px: 640\n", "  width_px: [640\n")),
              StartsWith("x.yaml:5: YAML syntax error: "));
}

TEST(CheckedYaml, BadEnumListsTheAllowedValues) {
  EXPECT_EQ(
      ErrorOf(Edited("  mount: forward\n", "  mount: front\n")),
      "x.yaml:3: camera.mount: unknown value 'front' (allowed: forward, side, fixed, gimbal)");
  EXPECT_EQ(ErrorOf(Edited("maneuver: overflight\n", "maneuver: loitre\n")),
            "x.yaml:1: maneuver: unknown value 'loitre' (allowed: overflight, loiter) (did you "
            "mean 'loiter'?)");
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "estimator: {linearization: newton}\n"),
              HasSubstr("estimator.linearization: unknown value 'newton' (allowed: paper_single, "
                        "iterated)"));
}

TEST(CheckedYaml, MissingRequiredKeyNamesTheParentLine) {
  EXPECT_EQ(ErrorOf(Edited("  mount: forward\n", "")),
            "x.yaml:2: missing required key 'mount' in 'camera'");
  EXPECT_EQ(ErrorOf(Edited("  shot_time_s: 5\n", "")),
            "x.yaml:12: missing required key 'shot_time_s' in 'target'");
  EXPECT_EQ(ErrorOf(Edited("  line:\n    length_m: 100\n", "")),
            "x.yaml:7: missing required key 'line' in 'flight' (flight.path is line)");
  EXPECT_EQ(ErrorOf(Edited("maneuver: overflight\n", "")),
            "x.yaml:1: missing required key 'maneuver' at top level");
  EXPECT_THAT(ErrorOf(Edited("goi: {north_m: 0, east_m: 0}\n", "")),
              HasSubstr("missing required key 'goi' at top level"));
}

TEST(CheckedYaml, OverridesApplyBeforeReading) {
  const Scenario s =
      LoadScenario(PaperFile("overflight.yaml"),
                   {"camera.fov_deg=40", "sensors.sigma_px=0.5", "estimator.linearization=iterated",
                    "estimator.max_wls_iterations = 7", "camera.distortion.k1=-0.1"});
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.fx_px, 512.0 / std::tan(20.0 * kPi / 180.0));
  EXPECT_DOUBLE_EQ(s.sensors.sigma_px, 0.5);
  EXPECT_EQ(s.estimator.linearization, WlsLinearization::kIterated);
  EXPECT_EQ(s.estimator.max_wls_iterations, 7);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.distortion.k1, -0.1);

  // Blocks the file lacks are made; later overrides win.
  const Scenario t = LoadScenarioFromString(
      kMinimal, "x.yaml",
      {"estimator.rectification=measured_attitude", "sensors.yaw_bias_deg=10",
       "sensors.yaw_bias_deg=12", "name=from-cli"});
  EXPECT_EQ(t.estimator.rectification, OverflightRectification::kMeasuredAttitude);
  EXPECT_DOUBLE_EQ(t.sensors.yaw_bias_deg, 12.0);
  EXPECT_EQ(t.name, "from-cli");

  const Scenario loiter =
      LoadScenario(PaperFile("loiter.yaml"), {"flight.arc.direction=counterclockwise"});
  EXPECT_EQ(loiter.flight.arc.direction, ArcDirection::kCounterClockwise);
}

TEST(CheckedYaml, OverrideErrorsNameTheOverride) {
  EXPECT_THAT(ErrorOfFile(PaperFile("overflight.yaml"), {"sensors.sigma_pxx=0.5"}),
              AllOf(StartsWith("--set sensors.sigma_pxx=0.5: unknown key 'sigma_pxx' in "
                               "'sensors' (known: gps_rate_hz, "),
                    HasSubstr("did you mean 'sigma_px'?")));
  EXPECT_THAT(ErrorOf(kMinimal, {"foo.bar=1"}),
              StartsWith("--set foo.bar=1: unknown key 'foo' at top level"));
  EXPECT_EQ(ErrorOf(kMinimal, {"camera.width_px=abc"}),
            "--set camera.width_px=abc: camera.width_px: expected an integer, got 'abc'");
  EXPECT_THAT(ErrorOfFile(PaperFile("overflight.yaml"), {"camera.fx_px=500"}),
              StartsWith("--set camera.fx_px=500: camera: give either fov_deg"));
  EXPECT_THAT(ErrorOf(kMinimal, {"camera.mount.side=1"}),
              StartsWith("--set camera.mount.side=1: 'camera.mount' holds 'forward', not a map"));
  EXPECT_EQ(ErrorOf(kMinimal, {"sensors.sigma_px"}),
            "--set sensors.sigma_px: malformed override; expected path.to.key=value");
  EXPECT_EQ(ErrorOf(kMinimal, {"=3"}),
            "--set =3: malformed override; the key path before '=' is empty");
  EXPECT_EQ(ErrorOf(kMinimal, {"sensors..sigma_px=3"}),
            "--set sensors..sigma_px=3: malformed override; empty key in the path "
            "'sensors..sigma_px'");
  EXPECT_THAT(ErrorOf(kMinimal, {"sensors.sigma_px=[1"}),
              StartsWith("--set sensors.sigma_px=[1: cannot read the value as YAML"));
}

}  // namespace
}  // namespace geoloc::scenes
