// End to end in CI: a small rendered overflight, loiter, waypoint flight,
// orbit and gimbal pass (<= 60 frames each) go through render -> AprilTag -> estimate, and must
// locate the target within bounds derived from the synthetic mode at the
// same settings (independent truth: the synthetic Monte Carlo's spread).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

struct Case {
  const char* name;
  const char* file;
  const char* frame_rate;  // camera frames per second, so that a flight has <= 60 frames
};

class RenderedPipeline : public ::testing::TestWithParam<Case> {};

TEST_P(RenderedPipeline, LocatesTheTargetWithinTheSyntheticSpread) {
#ifdef GEOLOC_SANITIZE
  GTEST_SKIP() << "rendering 120 frames under the sanitizers takes too long; the release "
                  "suite runs this test";
#endif
  const Case c = GetParam();
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/" + c.file;
  const std::vector<std::string> sets = {std::string("camera.frame_rate_hz=") + c.frame_rate,
                                         "render.spp=1"};
  const scenes::Scenario s = scenes::LoadScenario(path, sets);
  ASSERT_LE(FrameCount(s), 60);

  RenderedObservationSource source(s, 1, 0);  // the scenario's detector block
  const Observations obs = CollectObservations(s, source);
  const DetectionStats det = SummarizeDetections(obs);
  const RunResult rendered = EstimateAndScore(s, obs, 0);

  // The detector saw the GOI in most frames where it is wholly in view, and
  // its centres agree with the analytic ones.
  EXPECT_GE(det.goi_detected, 0.9 * det.goi_in_view - 2) << c.name;
  EXPECT_LT(det.error_px.rms, 0.3) << c.name;
  std::printf("[ rendered ] %s: %d frames, GOI %d/%d, target %d/%d, centre error %.3f px rms\n",
              c.name, obs.frames_flown, det.goi_detected, det.goi_in_view, det.target_detected,
              det.target_in_view, det.error_px.rms);

  // The synthetic mode at the same settings, its pixel noise set to the
  // measured detection error: 100 runs give each error's spread.
  std::vector<std::string> synthetic_sets = sets;
  synthetic_sets.push_back("sensors.sigma_px=" + std::to_string(std::max(det.error_px.rms, 0.05)));
  const scenes::Scenario synthetic = scenes::LoadScenario(path, synthetic_sets);
  MonteCarloOptions mc;
  mc.runs = 100;
  mc.seed = 1000;
  const MonteCarloResult spread = RunMonteCarlo(synthetic, mc);

  for (const char* method : {"paper", "joint", "joint_fused"}) {
    const MethodResult* r = rendered.Find(method);
    const MethodStats* m = spread.Find(method);
    ASSERT_TRUE(r && m) << method;
    ASSERT_TRUE(r->ok) << c.name << " " << method << ": " << r->reason << ": " << r->message;
    ASSERT_GE(m->succeeded, 95) << method;
    // Within 4 rms of the synthetic spread (a 4-sigma bound for each axis).
    auto bound = [](const ErrorStats& e) { return 4.0 * e.rms + 1e-3; };
    EXPECT_LT(std::abs(r->target_error_ned_m.x()), bound(m->north_m)) << c.name << " " << method;
    EXPECT_LT(std::abs(r->target_error_ned_m.y()), bound(m->east_m)) << c.name << " " << method;
    EXPECT_LT(std::abs(r->h_error_m), bound(m->h_m)) << c.name << " " << method;
    EXPECT_LT(std::abs(r->yaw_bias_error_deg), bound(m->yaw_bias_deg)) << c.name << " " << method;
    std::printf(
        "[ rendered ] %s %-11s target error N %6.2f E %6.2f m (synthetic rms %5.2f %5.2f), "
        "dpsi %6.2f deg (%5.2f)\n",
        c.name, method, r->target_error_ned_m.x(), r->target_error_ned_m.y(), m->north_m.rms,
        m->east_m.rms, r->yaw_bias_error_deg, m->yaw_bias_deg.rms);
  }
}

INSTANTIATE_TEST_SUITE_P(Tags, RenderedPipeline,
                         ::testing::Values(Case{"overflight", "overflight_tags.yaml", "1.75"},
                                           Case{"loiter", "loiter_tags.yaml", "0.59"},
                                           // Fillet turns with bank and a climb (55 frames).
                                           Case{"waypoints", "waypoints_tags.yaml", "1.0"},
                                           // Wind, bank and jitter (57 frames).
                                           Case{"orbit", "orbit_tags.yaml", "0.9"},
                                           // A gimbal pointing at the GOI (54 frames).
                                           Case{"gimbal", "gimbal_tags.yaml", "2.0"}),
                         [](const auto& info) { return std::string(info.param.name); });

// Without explicit options the source takes the scenario's detector block.
TEST(RenderedSource, TakesTheScenariosDetectorSettings) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
                           {"detector.quad_decimate=2", "detector.max_hamming=1"});
  const RenderedObservationSource source(s, 1, 0);
  EXPECT_EQ(source.options().detector.quad_decimate, 2.0);
  EXPECT_EQ(source.options().max_hamming, 1);
}

TEST(RenderedSource, ScenarioWithoutAWorldIsAClearError) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  try {
    RenderedObservationSource source(s, 1, 0);
    FAIL() << "expected an error";
  } catch (const scenes::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("world"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overflight.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace geoloc::harness
