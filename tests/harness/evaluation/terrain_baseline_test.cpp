// The terrain baseline on a tilted-plane world (issue 16): the raw-yaw ray
// cast onto the scenario's terrain, checked against the closed-form
// meeting of the (biased) ray with the plane; and the shared-plane error
// report.md states, against the ray's meeting with the GOI's plane.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"
#include "geoloc_test/gltf_files.h"

namespace geoloc::harness {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlopeDeg = 8.0, kAspectDeg = 100.0;

std::string PaperText() {
  std::ifstream in(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's overflight over a plane through the target, noise free.
scenes::Scenario OnTiltedPlane(double yaw_bias_deg) {
  const std::string world =
      "world:\n  ground: {kind: tilted_plane, down_m: 0, north_m: 58, east_m: 5, slope_deg: " +
      std::to_string(kSlopeDeg) + ", aspect_deg: " + std::to_string(kAspectDeg) + "}\n";
  return scenes::LoadScenarioFromString(
      PaperText() + world, std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml",
      {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0", "sensors.sigma_yaw_deg=0",
       "sensors.sigma_pitch_deg=0", "sensors.sigma_roll_deg=0", "sensors.sigma_px=0",
       "sensors.yaw_bias_deg=" + std::to_string(yaw_bias_deg), "estimator.methods=[terrain]"});
}

Eigen::Vector3d ShotCamera(const scenes::Scenario& s) {
  const int shot = static_cast<int>(std::lround(s.target.shot_time_s * s.camera.frame_rate_hz));
  return scenes::Trajectory(s.flight).At(scenes::FrameTime(s, shot)).p_in_nav;
}

// Where the ray from c along d meets down = d0 + gn (n - n0) + ge (e - e0).
Eigen::Vector3d MeetPlane(const Eigen::Vector3d& c, const Eigen::Vector3d& d, double d0, double n0,
                          double e0, double gn, double ge) {
  const double s =
      (d0 + gn * (c.x() - n0) + ge * (c.y() - e0) - c.z()) / (d.z() - gn * d.x() - ge * d.y());
  return c + s * d;
}

TEST(TerrainBaseline, CastsOntoTheTiltedPlaneOfTheWorld) {
  const double g = std::tan(kSlopeDeg * kPi / 180.0);
  const double gn = g * std::cos(kAspectDeg * kPi / 180.0);
  const double ge = g * std::sin(kAspectDeg * kPi / 180.0);
  for (const double bias_deg : {0.0, 30.0}) {
    const scenes::Scenario s = OnTiltedPlane(bias_deg);
    const Eigen::Vector3d c = ShotCamera(s);
    const Eigen::Vector3d& t = s.target.p_in_nav;
    // The measured yaw is the true one plus the bias: the raw ray is the
    // true one turned by the bias about down (clockwise seen from above).
    const double b = bias_deg * kPi / 180.0;
    Eigen::Matrix3d yaw;
    yaw << std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b), 0, 0, 0, 1;
    const Eigen::Vector3d d = yaw * (t - c);
    const Eigen::Vector3d on_slope = MeetPlane(c, d, 0.0, 58.0, 5.0, gn, ge) - t;
    const Eigen::Vector3d on_flat = MeetPlane(c, d, t.z(), 0, 0, 0, 0) - t;
    MonteCarloOptions o;
    o.runs = 1;
    const MonteCarloResult r = RunMonteCarlo(s, o);
    const MethodStats* m = r.Find("terrain");
    ASSERT_TRUE(m && m->succeeded == 1) << bias_deg;
    std::printf(
        "[terrain] bias %.0f deg: error N %.4f E %.4f U %.4f m, plane-cast N %.4f E %.4f "
        "U %.4f, flat-cast N %.4f E %.4f\n",
        bias_deg, m->north_m.mean, m->east_m.mean, m->up_m.mean, on_slope.x(), on_slope.y(),
        -on_slope.z(), on_flat.x(), on_flat.y());
    EXPECT_NEAR(m->north_m.mean, on_slope.x(), 1e-6) << bias_deg;
    EXPECT_NEAR(m->east_m.mean, on_slope.y(), 1e-6) << bias_deg;
    EXPECT_NEAR(m->up_m.mean, -on_slope.z(), 1e-6) << bias_deg;
    if (bias_deg == 0.0) {
      EXPECT_LT(on_slope.norm(), 1e-9);  // noise free, unbiased: the target itself
    } else {
      EXPECT_GT((on_slope - on_flat).norm(), 1.0) << "the slope must matter to this test";
    }
  }
}

// The same cast onto a glTF ground (renderer/gltf_terrain.h): one quad
// 1024 m across through the target, down = 0.125 (n - 58) - 0.0625 (e - 5),
// whose corners are exact in the file's floats, so that the mesh is the
// plane and the closed form holds to the same 1e-6 m.
TEST(TerrainBaseline, CastsOntoAGltfGroundAsOntoItsPlane) {
  ProvideImagingModule(&LinkedImagingModule());  // the glTF is read by the image module
  const double gn = 0.125, ge = -0.0625;
  const auto down = [&](double n, double e) { return gn * (n - 58.0) + ge * (e - 5.0); };
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_gltf_baseline_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<Eigen::Vector3d> corners;
  for (const auto& [n, e] :
       {std::pair{570.0, 517.0}, {570.0, -507.0}, {-454.0, -507.0}, {-454.0, 517.0}}) {
    corners.emplace_back(n, e, down(n, e));
  }
  test::WriteNedGltf((dir / "quad.gltf").string(), corners, {0, 1, 2, 0, 2, 3});
  for (const double bias_deg : {0.0, 30.0}) {
    scenes::Scenario s = scenes::LoadScenarioFromString(
        PaperText() + "world:\n  ground: {kind: gltf, gltf: quad.gltf}\n", "quad.yaml",
        {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0", "sensors.sigma_yaw_deg=0",
         "sensors.sigma_pitch_deg=0", "sensors.sigma_roll_deg=0", "sensors.sigma_px=0",
         "sensors.yaw_bias_deg=" + std::to_string(bias_deg), "estimator.methods=[terrain]"});
    s.source_path = (dir / "quad.yaml").string();
    // The model the baseline gets is the quad's plane.
    const estimator::TerrainDownFunction model = TerrainModelFor(s);
    EXPECT_NEAR(model(100.0, -40.0), down(100.0, -40.0), 1e-12);
    EXPECT_TRUE(std::isnan(model(600.0, 0.0)));  // off the quad: no ground
    const Eigen::Vector3d c = ShotCamera(s);
    const Eigen::Vector3d& t = s.target.p_in_nav;
    const double b = bias_deg * kPi / 180.0;
    Eigen::Matrix3d yaw;
    yaw << std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b), 0, 0, 0, 1;
    const Eigen::Vector3d on_quad = MeetPlane(c, yaw * (t - c), 0.0, 58.0, 5.0, gn, ge) - t;
    MonteCarloOptions o;
    o.runs = 1;
    const MonteCarloResult r = RunMonteCarlo(s, o);
    const MethodStats* m = r.Find("terrain");
    ASSERT_TRUE(m && m->succeeded == 1) << bias_deg;
    EXPECT_NEAR(m->north_m.mean, on_quad.x(), 1e-6) << bias_deg;
    EXPECT_NEAR(m->east_m.mean, on_quad.y(), 1e-6) << bias_deg;
    EXPECT_NEAR(m->up_m.mean, -on_quad.z(), 1e-6) << bias_deg;
    if (bias_deg != 0.0) {
      EXPECT_GT(on_quad.norm(), 1.0) << "the bias must matter to this test";
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(SharedPlaneError, IsTheRaysMeetingWithTheGoiPlane) {
  const Eigen::Vector3d uav(-40, 3, -45), goi(0, 0, 0);
  for (const double up : {5.0, -2.0, 0.5}) {
    const Eigen::Vector3d target(58, 5, -up);
    const Eigen::Vector3d on_goi_plane = MeetPlane(uav, target - uav, goi.z(), 0, 0, 0, 0);
    const double beyond = std::hypot(on_goi_plane.x() - uav.x(), on_goi_plane.y() - uav.y()) -
                          std::hypot(target.x() - uav.x(), target.y() - uav.y());
    ASSERT_TRUE(SharedPlaneErrorM(uav, goi, target).has_value()) << up;
    EXPECT_NEAR(*SharedPlaneErrorM(uav, goi, target), beyond, 1e-9) << up;
  }
  EXPECT_FALSE(SharedPlaneErrorM(uav, goi, Eigen::Vector3d(58, 5, -50)).has_value());
}

// The formula against the estimator: noise free, the paper method's
// horizontal error for a target 3 m above the GOI is the predicted one.
TEST(SharedPlaneError, IsThePaperMethodsNoiseFreeHorizontalError) {
  const scenes::Scenario s = scenes::LoadScenarioFromString(
      PaperText(), std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml",
      {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0", "sensors.sigma_yaw_deg=0",
       "sensors.sigma_pitch_deg=0", "sensors.sigma_roll_deg=0", "sensors.sigma_px=0",
       "target.down_m=-3", "estimator.methods=[paper]", "estimator.linearization=iterated"});
  MonteCarloOptions o;
  o.runs = 1;
  const MonteCarloResult r = RunMonteCarlo(s, o);
  const MethodStats* m = r.Find("paper");
  ASSERT_TRUE(m && m->succeeded == 1);
  const double predicted =
      SharedPlaneErrorM(ShotCamera(s), s.goi.p_in_nav, s.target.p_in_nav).value();
  std::printf("[shared plane] paper horizontal error %.6f m, predicted %.6f m\n",
              std::hypot(m->north_m.mean, m->east_m.mean), predicted);
  EXPECT_NEAR(std::hypot(m->north_m.mean, m->east_m.mean), predicted, 1e-4);
}

TEST(SharedPlaneError, ReportsSayItOnlyWhenTheTargetLeavesTheGoisPlane) {
  scenes::Scenario s = OnTiltedPlane(0.0);
  const Eigen::Vector3d uav(-40, 3, -45);
  Observations obs;
  obs.target_in_view = true;
  obs.target_shot_time_s = 32.0;
  for (const double t : {31.75, 32.0, 32.25}) {
    FrameObservation f;
    f.time_s = t;
    f.truth.p_in_nav = uav + Eigen::Vector3d(t - 32.0, 0, 0);
    obs.frames.push_back(f);
  }
  obs.target_bearing.nav.p_in_nav = uav + Eigen::Vector3d(3, -2, 1);  // measured: noisy
  EXPECT_EQ(SharedPlaneNote(s, obs), "");                             // both at down 0
  s.target.p_in_nav.z() = -5.0;
  const std::string note = SharedPlaneNote(s, obs);
  char expected[64];  // from the true position at the shot frame
  std::snprintf(expected, sizeof expected, "%.2f m horizontally beyond",
                SharedPlaneErrorM(uav, s.goi.p_in_nav, s.target.p_in_nav).value());
  EXPECT_NE(note.find("the target stands 5.00 m above the GOI"), std::string::npos) << note;
  EXPECT_NE(note.find(expected), std::string::npos) << note << " / " << expected;
  obs.target_in_view = false;
  EXPECT_EQ(SharedPlaneNote(s, obs), "");  // not in view at the shot
  obs.target_in_view = true;
  obs.truth_known.points = false;
  EXPECT_EQ(SharedPlaneNote(s, obs), "");  // no truth
}

}  // namespace
}  // namespace geoloc::harness
