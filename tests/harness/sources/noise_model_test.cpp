// estimator.noise_model: the estimators weigh the data with the assumed
// noise, the simulation draws the true noise, and the Cramer-Rao bound is the
// true noise's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

std::string Loiter() { return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml"; }

TEST(NoiseModel, EstimatorsAssumeItTheSimulationAndTheBoundUseTheSensors) {
  const scenes::Scenario plain = scenes::LoadScenario(Loiter());
  const scenes::Scenario s = scenes::LoadScenario(
      Loiter(), {"estimator.noise_model.sigma_yaw_deg=2", "estimator.noise_model.sigma_px=3"});
  const estimator::MeasurementNoise assumed = NoiseModelFor(s);
  EXPECT_DOUBLE_EQ(assumed.sigma_yaw_rad, geometry::DegToRad(2.0));
  EXPECT_DOUBLE_EQ(assumed.sigma_image_x, 3.0 / s.camera.intrinsics.fx_px);
  EXPECT_DOUBLE_EQ(assumed.sigma_down_m, s.sensors.sigma_baro_m);  // unset: the sensors'
  const estimator::MeasurementNoise truth = TrueNoiseModelFor(s);
  EXPECT_DOUBLE_EQ(truth.sigma_yaw_rad, geometry::DegToRad(s.sensors.sigma_yaw_deg));
  EXPECT_DOUBLE_EQ(truth.sigma_image_x, s.sensors.sigma_px / s.camera.intrinsics.fx_px);

  // The same simulated bearings (the noise is drawn from the sensors), other
  // weights: the paper's calibration moves, the target's truth does not.
  const RunResult a = RunSynthetic(plain, 5, 0);
  const RunResult b = RunSynthetic(s, 5, 0);
  EXPECT_EQ(a.goi_bearings, b.goi_bearings);
  ASSERT_TRUE(a.Find("paper")->ok && b.Find("paper")->ok);
  EXPECT_NE(a.Find("paper")->yaw_bias_deg, b.Find("paper")->yaw_bias_deg);
  EXPECT_EQ(a.Find("usual")->target_in_nav, b.Find("usual")->target_in_nav);  // no weights

  // The bound is of the simulated noise, whatever the estimators assume.
  MonteCarloOptions o;
  o.runs = 2;
  const MonteCarloResult ra = RunMonteCarlo(plain, o);
  const MonteCarloResult rb = RunMonteCarlo(s, o);
  ASSERT_TRUE(ra.crlb.ok && rb.crlb.ok) << ra.crlb.message << rb.crlb.message;
  EXPECT_EQ(ra.crlb.yaw_bias_sigma_deg, rb.crlb.yaw_bias_sigma_deg);
  EXPECT_EQ(ra.crlb.h_sigma_m, rb.crlb.h_sigma_m);
}

TEST(NoiseModel, PinnedWeightsKeepTheJointEstimatorWorkingWithOneSourceOn) {
  // Only the AHRS pitch noise simulated. Told that every other sigma is 0,
  // the joint estimator's weights are degenerate (it did not converge here);
  // told the full model, it weighs the data as with every source on.
  std::vector<std::string> pitch_only = {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0",
                                         "sensors.sigma_yaw_deg=0",      "sensors.sigma_roll_deg=0",
                                         "sensors.sigma_px=0",           "sensors.yaw_bias_deg=0"};
  pitch_only.push_back(
      "estimator.noise_model={sigma_horizontal_m: 0.6, sigma_baro_m: 1.5, sigma_yaw_deg: 5, "
      "sigma_pitch_deg: 5, sigma_roll_deg: 5, sigma_px: 1}");
  const scenes::Scenario s = scenes::LoadScenario(Loiter(), pitch_only);
  for (std::uint64_t run = 0; run < 3; ++run) {
    const RunResult result = RunSynthetic(s, 1, run);  // Find points into it
    const MethodResult& joint = *result.Find("joint");
    ASSERT_TRUE(joint.ok) << "run " << run << ": " << joint.message;
    // The calibration averages the pitch noise of ~300 frames: its errors
    // are a fraction of the 5 deg and of the metres a single frame gives.
    EXPECT_LT(std::abs(joint.yaw_bias_error_deg), 1.0) << "run " << run;
    EXPECT_LT(std::abs(joint.h_error_m), 1.0) << "run " << run;
  }
}

// A gimbal's report noise is in both models (camera.gimbal.report), the
// assumed one overridden by estimator.noise_model.sigma_pan_deg and
// sigma_tilt_deg; a fixed mount has none, and refuses the override.
TEST(NoiseModel, TheGimbalReportNoiseAndItsOverride) {
  const std::string gimbal = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/gimbal_tags.yaml";
  const scenes::Scenario s =
      scenes::LoadScenario(gimbal, {"estimator.noise_model.sigma_pan_deg=0.7"});
  ASSERT_EQ(s.camera.gimbal.report.sigma_pan_deg, 0.1);
  const estimator::MeasurementNoise assumed = NoiseModelFor(s);
  EXPECT_DOUBLE_EQ(assumed.sigma_pan_rad, geometry::DegToRad(0.7));
  EXPECT_DOUBLE_EQ(assumed.sigma_tilt_rad, geometry::DegToRad(0.1));  // unset: the report's
  const estimator::MeasurementNoise truth = TrueNoiseModelFor(s);
  EXPECT_DOUBLE_EQ(truth.sigma_pan_rad, geometry::DegToRad(0.1));
  EXPECT_DOUBLE_EQ(truth.sigma_tilt_rad, geometry::DegToRad(0.1));

  const scenes::Scenario fixed = scenes::LoadScenario(Loiter());
  EXPECT_EQ(NoiseModelFor(fixed).sigma_pan_rad, 0.0);
  EXPECT_EQ(TrueNoiseModelFor(fixed).sigma_tilt_rad, 0.0);
  auto error_of = [](const std::string& path, const std::string& set) {
    try {
      scenes::LoadScenario(path, {set});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_THAT(error_of(Loiter(), "estimator.noise_model.sigma_pan_deg=1"),
              ::testing::HasSubstr("estimator.noise_model.sigma_pan_deg is the noise of a "
                                   "gimbal's reported angle, but camera.mount is not gimbal"));
  EXPECT_THAT(error_of(gimbal, "estimator.noise_model.sigma_tilt_deg=-1"),
              ::testing::HasSubstr("estimator.noise_model.sigma_tilt_deg"));
}

}  // namespace
}  // namespace geoloc::harness
