// A rendered study against the synthetic model it is meant to validate
// (issue 13's acceptance): the bundled sensor-noise sweep
// (scenes/studies/image_formation.yaml, rendered in tag windows) and, at
// each of its points, the synthetic mode run with the pixel noise set to the
// detection error that point measured (per axis, against the analytic
// centres). Same seed, so run i of both draws the same navigation noise
// (common random numbers): what differs is the frames, detections and misses
// against white pixel noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

TEST(RenderedStudy, SensorNoiseSweepMatchesSyntheticAtTheMeasuredDetectionSigma) {
#ifdef GEOLOC_SANITIZE
  // Rendering under the sanitizers is about 5x slower: 4 runs exercise the
  // code, too few for the 1.1 bound (joint north drew 1.12 on them); the
  // release suite checks the ratios on 20.
  const int runs = 4;
  const bool check_ratios = false;
#else
  const int runs = 20;
  const bool check_ratios = true;
#endif
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/studies/image_formation.yaml";
  const std::vector<std::string> sets = {"estimator.methods=[paper,joint]"};
  const std::vector<SweepAxis> axes = {
      ParseVary("render.noise.electrons_at_white=300,1000,3000,30000")};
  ProvideImagingModule(&LinkedImagingModule());  // the test links the image pipeline
  StudyOptions o;
  o.runs = runs;
  const StudyResult rendered =
      RunStudy(path, sets, axes, GridPoints(axes, SourceMode::kRendered), o);
  ASSERT_EQ(rendered.results.size(), 4u);

  for (size_t k = 0; k < rendered.results.size(); ++k) {
    const nlohmann::json& rec = rendered.results[k].record;
    const std::string value = rendered.points[k].values.at(0);
    const nlohmann::json& det = rec["detection"];
    ASSERT_TRUE(det.is_object()) << "point " << k;
    EXPECT_GT(det["detection_rate"].get<double>(), 0.9) << "electrons_at_white " << value;
    const double sigma_px = det["error_px"]["rms"].get<double>();
    ASSERT_GT(sigma_px, 0.0);

    std::vector<std::string> synthetic_sets = sets;
    synthetic_sets.push_back("render.noise.electrons_at_white=" + value);
    synthetic_sets.push_back("sensors.sigma_px=" + std::to_string(sigma_px));
    MonteCarloOptions mc;
    mc.runs = runs;
    mc.seed = o.seed;
    const MonteCarloResult synthetic =
        RunMonteCarlo(scenes::LoadScenario(path, synthetic_sets), mc);

    for (const char* method : {"paper", "joint"}) {
      const MethodStats* m = synthetic.Find(method);
      ASSERT_TRUE(m) << method;
      ASSERT_EQ(m->succeeded, runs) << method;
      const nlohmann::json& q = rec["figures"][method]["quantities"];
      ASSERT_EQ(q["north_m"]["count"].get<int>(), runs) << method << " at " << value;
      // Tables IV and V: the rms of the north and the east error.
      for (const auto& [name, stats] :
           {std::pair<const char*, const ErrorStats*>{"north_m", &m->north_m},
            {"east_m", &m->east_m}}) {
        const double ratio = q[name]["rms"].get<double>() / stats->rms;
        std::printf(
            "[ sensor noise ] electrons_at_white %6s: detection %.4f px; %-5s %-7s rms rendered "
            "%.3f, synthetic %.3f m: ratio %.3f\n",
            value.c_str(), sigma_px, method, name, q[name]["rms"].get<double>(), stats->rms, ratio);
        if (!check_ratios) continue;
        EXPECT_GT(ratio, 1.0 / 1.1) << method << " " << name << " at " << value;
        EXPECT_LT(ratio, 1.1) << method << " " << name << " at " << value;
      }
    }
  }
}

}  // namespace
}  // namespace geoloc::harness
