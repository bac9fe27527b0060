// The paper's one-ground-plane assumption, broken on purpose (issue 16): the
// target 5 m above the GOI's plane. The single shot (eq (2)) intersects the
// target's ray with the plane at the GOI's height, so a target above it is
// placed where its ray meets that plane: farther along the ray by the
// ratio of the depths, and 5 m low. That prediction is analytic; the
// noise-free synthetic run must give it, and the rendered pipeline must
// agree with the synthetic one at the same seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace {

// Where the single shot's ray from the true camera to the true target meets
// the GOI's plane (down = goi.down), minus the target: the error of a
// noise-free single shot that assumes the plane.
Eigen::Vector3d PlaneAssumptionError(const scenes::Scenario& s) {
  const int shot = static_cast<int>(std::lround(s.target.shot_time_s * s.camera.frame_rate_hz));
  const Eigen::Vector3d c = scenes::Trajectory(s.flight).At(scenes::FrameTime(s, shot)).p_in_nav;
  const Eigen::Vector3d& t = s.target.p_in_nav;
  const double scale = (s.goi.p_in_nav.z() - c.z()) / (t.z() - c.z());
  return c + scale * (t - c) - t;
}

std::vector<std::string> NoNoise() {
  return {"sensors.sigma_horizontal_m=0",    "sensors.sigma_baro_m=0",   "sensors.sigma_yaw_deg=0",
          "sensors.sigma_pitch_deg=0",       "sensors.sigma_roll_deg=0", "sensors.sigma_px=0",
          "estimator.linearization=iterated"};
}

TEST(TargetAboveTheGoiPlane, NoiseFreeErrorIsTheRaysMeetingWithThePlane) {
  for (const char* maneuver : {"overflight", "loiter"}) {
    std::vector<std::string> sets = NoNoise();
    sets.push_back("target.down_m=-5");
    sets.push_back("estimator.methods=[paper,joint]");
    const scenes::Scenario s = scenes::LoadScenario(
        std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + maneuver + ".yaml", sets);
    const Eigen::Vector3d predicted = PlaneAssumptionError(s);
    EXPECT_NEAR(predicted.z(), 5.0, 1e-9) << maneuver;  // placed on the plane: 5 m low (down +)
    MonteCarloOptions o;
    o.runs = 1;
    const MonteCarloResult r = RunMonteCarlo(s, o);
    for (const char* method : {"paper", "joint"}) {
      const MethodStats* m = r.Find(method);
      ASSERT_TRUE(m && m->succeeded == 1) << maneuver << " " << method;
      std::printf("[ plane ] %s %s: error N %.4f E %.4f U %.4f m, predicted N %.4f E %.4f U %.4f\n",
                  maneuver, method, m->north_m.mean, m->east_m.mean, m->up_m.mean, predicted.x(),
                  predicted.y(), -predicted.z());
      EXPECT_NEAR(m->north_m.mean, predicted.x(), 1e-4) << maneuver << " " << method;
      EXPECT_NEAR(m->east_m.mean, predicted.y(), 1e-4) << maneuver << " " << method;
      EXPECT_NEAR(m->up_m.mean, -predicted.z(), 1e-4) << maneuver << " " << method;
    }
  }
}

// Rendered against synthetic, at flight-test noise (at the paper's 5 deg
// the 6 m bias would sit inside a 10 m spread), the same 20 run seeds, the
// target's tag raised with the target. Paired run by run, the mean error of
// the two modes must agree within three standard errors of the paired
// difference, and both must show the predicted bias.
TEST(TargetAboveTheGoiPlane, RenderedAgreesWithSyntheticOnTheBias) {
#ifdef GEOLOC_SANITIZE
  GTEST_SKIP() << "20 rendered flights under the sanitizers take too long; the release suite "
                  "runs this test";
#endif
  ProvideImagingModule(&LinkedImagingModule());  // the test links the image pipeline
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml";
  std::vector<std::string> sets = {"sensors.sigma_horizontal_m=0.2", "sensors.sigma_baro_m=1",
                                   "sensors.sigma_yaw_deg=1",        "sensors.sigma_pitch_deg=1",
                                   "sensors.sigma_roll_deg=1",       "target.down_m=-5",
                                   "world.tags[1].down_m=-5",        "estimator.methods=[paper]"};
  const int runs = 20;
  MonteCarloOptions o;
  o.runs = runs;
  o.mode = SourceMode::kRendered;
  const scenes::Scenario rendered_s = scenes::LoadScenario(path, sets);
  const MonteCarloResult rendered = RunMonteCarlo(rendered_s, o);
  ASSERT_GT(rendered.detection.error_px.count, 0);
  sets.push_back("sensors.sigma_px=" + std::to_string(rendered.detection.error_px.rms));
  o.mode = SourceMode::kSynthetic;
  const scenes::Scenario synthetic_s = scenes::LoadScenario(path, sets);
  const MonteCarloResult synthetic = RunMonteCarlo(synthetic_s, o);
  const Eigen::Vector3d predicted = PlaneAssumptionError(synthetic_s);

  ASSERT_EQ(rendered.runs.size(), synthetic.runs.size());
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> d;
    double mean_r = 0.0, mean_s = 0.0;
    for (size_t i = 0; i < rendered.runs.size(); ++i) {
      const MethodResult* a = rendered.runs[i].Find("paper");
      const MethodResult* b = synthetic.runs[i].Find("paper");
      ASSERT_TRUE(a && b && a->ok && b->ok) << "run " << i;
      d.push_back(a->target_error_ned_m[axis] - b->target_error_ned_m[axis]);
      mean_r += a->target_error_ned_m[axis] / runs;
      mean_s += b->target_error_ned_m[axis] / runs;
    }
    double mean_d = 0.0, ss = 0.0;
    for (double x : d) mean_d += x / runs;
    for (double x : d) ss += (x - mean_d) * (x - mean_d);
    const double se = std::sqrt(ss / (runs - 1) / runs);
    std::printf(
        "[ plane ] rendered axis %d: mean error rendered %.3f, synthetic %.3f m (predicted %.3f); "
        "paired difference %.3f +- %.3f m\n",
        axis, mean_r, mean_s, predicted[axis], mean_d, se);
    EXPECT_LT(std::abs(mean_d), 3.0 * se + 0.02) << "axis " << axis;
  }
  // The bias shows through the noise: the mean north and down errors carry
  // the prediction's sign and at least half its size.
  EXPECT_GT(synthetic.Find("paper")->north_m.mean, 0.5 * predicted.x());
  EXPECT_LT(synthetic.Find("paper")->up_m.mean, -0.5 * predicted.z());
}

}  // namespace
}  // namespace geoloc::harness
