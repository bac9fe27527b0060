// The rendered mode against the synthetic model it validates, for the
// bundled waypoint, orbit and gimbal scenes (issue 16's acceptance): 20
// rendered runs measure the detection error (per axis, against the analytic
// centres); the synthetic mode then runs with sensors.sigma_px at that
// value, same seed (common random numbers: the same navigation and gimbal
// noise), and the rms of the target's north and east error (Tables IV and
// V) of the paper and the joint method must agree to within 10 %. The
// approach of rendered_study_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

class RenderedAgreement : public ::testing::TestWithParam<const char*> {};

TEST_P(RenderedAgreement, TablesIVAndVMatchSyntheticAtTheMeasuredDetectionSigma) {
#ifdef GEOLOC_SANITIZE
  // About 5x slower under the sanitizers: 2 runs exercise the code, too few
  // for the bound, which the release suite checks on 20.
  const int runs = 2;
  const bool check_ratios = false;
#else
  const int runs = 20;
  const bool check_ratios = true;
#endif
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/" + GetParam();
  const std::vector<std::string> sets = {"estimator.methods=[paper,joint]"};
  ProvideImagingModule(&LinkedImagingModule());  // the test links the image pipeline
  MonteCarloOptions o;
  o.runs = runs;
  o.seed = 1;
  o.mode = SourceMode::kRendered;
  const MonteCarloResult rendered = RunMonteCarlo(scenes::LoadScenario(path, sets), o);
  const double sigma_px = rendered.detection.error_px.rms;
  ASSERT_GT(sigma_px, 0.0);

  std::vector<std::string> synthetic_sets = sets;
  synthetic_sets.push_back("sensors.sigma_px=" + std::to_string(sigma_px));
  o.mode = SourceMode::kSynthetic;
  const MonteCarloResult synthetic = RunMonteCarlo(scenes::LoadScenario(path, synthetic_sets), o);

  for (const char* method : {"paper", "joint"}) {
    const MethodStats* r = rendered.Find(method);
    const MethodStats* m = synthetic.Find(method);
    ASSERT_TRUE(r && m) << method;
    ASSERT_EQ(r->succeeded, runs) << GetParam() << " " << method;
    ASSERT_EQ(m->succeeded, runs) << GetParam() << " " << method;
    for (const auto& [name, rs, ms] :
         {std::tuple<const char*, const ErrorStats*, const ErrorStats*>{"north_m", &r->north_m,
                                                                        &m->north_m},
          {"east_m", &r->east_m, &m->east_m}}) {
      const double ratio = rs->rms / ms->rms;
      std::printf(
          "[ agreement ] %-20s detection %.4f px; %-5s %-7s rms rendered %.3f, synthetic %.3f "
          "m: ratio %.3f\n",
          GetParam(), sigma_px, method, name, rs->rms, ms->rms, ratio);
      if (!check_ratios) continue;
      EXPECT_GT(ratio, 0.9) << GetParam() << " " << method << " " << name;
      EXPECT_LT(ratio, 1.1) << GetParam() << " " << method << " " << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Tags, RenderedAgreement,
                         ::testing::Values("waypoints_tags.yaml", "orbit_tags.yaml",
                                           "gimbal_tags.yaml"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('_'));
                         });

}  // namespace
}  // namespace geoloc::harness
