// A gimbal end to end (docs/conventions.md, "Gimbal: pan and tilt"): the
// reported angles' noise model, noise-free recovery through the reported
// mount in the synthetic mode, and the rendered frames of a gimbal scenario
// against the analytic projection through the reported angles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/dataset/time_offset.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

const std::string kGimbalTags = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/gimbal_tags.yaml";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// gimbal_tags.yaml with its gimbal mode lines replaced by `mode_lines`.
scenes::Scenario GimbalTagsWith(const std::string& mode_lines,
                                const std::vector<std::string>& sets) {
  std::string text = ReadText(kGimbalTags);
  const std::string from =
      "    mode: point_at\n    aim: goi                    # the optical axis through the GOI\n";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, from.size(), mode_lines);
  return scenes::LoadScenarioFromString(text, kGimbalTags, sets);
}

std::vector<std::string> NoiseFree() {
  return {"sensors.sigma_horizontal_m=0",
          "sensors.sigma_baro_m=0",
          "sensors.sigma_yaw_deg=0",
          "sensors.sigma_pitch_deg=0",
          "sensors.sigma_roll_deg=0",
          "sensors.sigma_px=0",
          "camera.gimbal.report.sigma_pan_deg=0",
          "camera.gimbal.report.sigma_tilt_deg=0",
          "estimator.linearization=iterated",
          "estimator.fixed_point_tolerance_deg=1e-10"};
}

TEST(GimbalReport, IsTruthPlusBiasPlusWhiteNoiseDrawnPerFrame) {
  scenes::GimbalReportSpec spec;
  spec.bias_pan_deg = 0.7;
  spec.bias_tilt_deg = -0.3;
  spec.sigma_pan_deg = 0.2;
  spec.sigma_tilt_deg = 0.5;
  const scenes::GimbalAngles truth{0.4, 0.8};
  // A function of (seed, run, frame) alone.
  const scenes::GimbalAngles a = ReportedGimbalAngles(spec, truth, 3, 2, 17);
  const scenes::GimbalAngles b = ReportedGimbalAngles(spec, truth, 3, 2, 17);
  EXPECT_EQ(a.pan_rad, b.pan_rad);
  EXPECT_EQ(a.tilt_rad, b.tilt_rad);
  EXPECT_NE(ReportedGimbalAngles(spec, truth, 3, 2, 18).pan_rad, a.pan_rad);
  EXPECT_NE(ReportedGimbalAngles(spec, truth, 3, 3, 17).pan_rad, a.pan_rad);
  // Its sample mean and spread over many frames are the bias and sigma.
  const int n = 20000;
  double sum[2] = {0, 0}, sum_sq[2] = {0, 0};
  for (int k = 0; k < n; ++k) {
    const scenes::GimbalAngles r = ReportedGimbalAngles(spec, truth, 1, 0, k);
    const double e[2] = {geometry::RadToDeg(r.pan_rad - truth.pan_rad),
                         geometry::RadToDeg(r.tilt_rad - truth.tilt_rad)};
    for (int i = 0; i < 2; ++i) {
      sum[i] += e[i];
      sum_sq[i] += e[i] * e[i];
    }
  }
  const double bias[2] = {spec.bias_pan_deg, spec.bias_tilt_deg};
  const double sigma[2] = {spec.sigma_pan_deg, spec.sigma_tilt_deg};
  for (int i = 0; i < 2; ++i) {
    const double mean = sum[i] / n;
    const double sd = std::sqrt(sum_sq[i] / n - mean * mean);
    EXPECT_NEAR(mean, bias[i], 4.0 * sigma[i] / std::sqrt(n)) << i;
    EXPECT_NEAR(sd, sigma[i], 4.0 * sigma[i] / std::sqrt(2.0 * n)) << i;
  }
}

TEST(GimbalSynthetic, FramesCarryTheTrueAnglesAndTheReportedOnesTheBearingsUse) {
  const scenes::Scenario s = scenes::LoadScenario(kGimbalTags);
  SyntheticObservationSource source(s, 5, 1);
  const Observations obs = CollectObservations(s, source);
  ASSERT_GT(obs.goi_bearings.size(), 50u);
  size_t next = 0;
  for (const FrameObservation& f : obs.frames) {
    ASSERT_TRUE(f.gimbal_truth && f.gimbal_reported);
    const scenes::GimbalAngles truth = scenes::TrueGimbalAngles(s, f.truth);
    EXPECT_EQ(f.gimbal_truth->pan_rad, truth.pan_rad);
    const scenes::GimbalAngles r =
        ReportedGimbalAngles(s.camera.gimbal.report, truth, 5, 1, f.frame_index);
    EXPECT_EQ(f.gimbal_reported->pan_rad, r.pan_rad);
    EXPECT_EQ(f.gimbal_reported->tilt_rad, r.tilt_rad);
    if (f.goi.detected) {
      ASSERT_LT(next, obs.goi_bearings.size());
      ASSERT_TRUE(obs.goi_bearings[next].R_body_from_camera);
      EXPECT_EQ(*obs.goi_bearings[next].R_body_from_camera, scenes::BodyFromGimbal(r));
      ++next;
    }
  }
  EXPECT_EQ(next, obs.goi_bearings.size());
}

// A rate-limited gimbal (camera.gimbal.max_rate_deg_s): the frames carry
// its track's angles (scenes::GimbalTrack), not the command, and their
// pixels are the projection through them; at 3 deg/s the pass outruns it
// and the GOI leaves the image in some frames.
TEST(GimbalSynthetic, ARateLimitedGimbalsFramesCarryItsTrack) {
  const scenes::Scenario s =
      scenes::LoadScenario(kGimbalTags, {"camera.gimbal.max_rate_deg_s=3", "sensors.sigma_px=0"});
  const scenes::GimbalTrack track(s);
  SyntheticObservationSource source(s, 5, 1);
  const scenes::CameraModel camera(s.camera.intrinsics);
  int lagging = 0, out_of_view = 0;
  for (int k = 0; k < source.frame_count(); ++k) {
    const FrameObservation f = source.Observe(k);
    ASSERT_TRUE(f.gimbal_truth);
    const scenes::GimbalAngles a = track.At(f.truth);
    EXPECT_EQ(f.gimbal_truth->pan_rad, a.pan_rad) << k;
    EXPECT_EQ(f.gimbal_truth->tilt_rad, a.tilt_rad) << k;
    lagging += a.pan_rad != scenes::CommandedGimbalAngles(s, f.truth).pan_rad ? 1 : 0;
    const auto px = ProjectAtTruth(camera, scenes::BodyFromGimbal(a), f.truth, s.goi.p_in_nav);
    EXPECT_EQ(f.goi.in_view, px.has_value()) << k;
    if (px && f.goi.detected) {
      EXPECT_EQ(f.goi.measured_px, *px) << k;
    }
    out_of_view += f.goi.in_view ? 0 : 1;
  }
  std::printf("[ gimbal ] 3 deg/s: %d of %d frames lag the command, the GOI out of view in %d\n",
              lagging, source.frame_count(), out_of_view);
  EXPECT_GT(lagging, 10);
  EXPECT_GT(out_of_view, 0);
}

struct Mode {
  const char* name;
  const char* lines;  // the camera.gimbal mode lines
};

class GimbalNoiseFreeRecovery : public ::testing::TestWithParam<Mode> {};

TEST_P(GimbalNoiseFreeRecovery, RecoversBiasAltitudeAndTargetThroughTheReportedMount) {
  const scenes::Scenario s = GimbalTagsWith(GetParam().lines, NoiseFree());
  const RunResult r = RunSynthetic(s, 7, 0);
  EXPECT_GT(r.goi_bearings, 10) << GetParam().name;
  for (const char* name : {"paper", "joint", "joint_fused"}) {
    const MethodResult& m = *r.Find(name);
    ASSERT_TRUE(m.ok) << GetParam().name << " " << name << ": " << m.reason << ": " << m.message;
    EXPECT_LT(std::abs(m.yaw_bias_error_deg), 1e-6 * s.sensors.yaw_bias_deg)
        << GetParam().name << " " << name;
    EXPECT_LT(std::abs(m.h_error_m), 1e-6 * s.flight.altitude_m) << GetParam().name << " " << name;
    EXPECT_LT(m.target_error_ned_m.norm(), 1e-6 * (s.target.p_in_nav.norm() + 1.0))
        << GetParam().name << " " << name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, GimbalNoiseFreeRecovery,
    ::testing::Values(Mode{"point_at", "    mode: point_at\n    aim: goi\n"},
                      Mode{"hold_depression",
                           "    mode: hold_depression\n    azimuth_deg: 90\n"
                           "    depression_deg: 45\n"},
                      Mode{"schedule",
                           "    mode: schedule\n    schedule:\n"
                           "      - {time_s: 0, pan_deg: 27, tilt_deg: 27}\n"
                           "      - {time_s: 13.33, pan_deg: 90, tilt_deg: 48}\n"
                           "      - {time_s: 26.67, pan_deg: 153, tilt_deg: 27}\n"}),
    [](const auto& info) { return std::string(info.param.name); });

// The mount the estimator is given matters: the same noise-free flight with
// a tilt bias the estimators do not know leaves an error (the test above is
// not passing for want of sensitivity).
TEST(GimbalSynthetic, AnUnknownTiltBiasShowsInTheEstimates) {
  std::vector<std::string> sets = NoiseFree();
  sets.push_back("camera.gimbal.report.bias_tilt_deg=0.5");
  const scenes::Scenario s = GimbalTagsWith("    mode: point_at\n    aim: goi\n", sets);
  const RunResult r = RunSynthetic(s, 7, 0);
  const MethodResult& joint = *r.Find("joint");
  ASSERT_TRUE(joint.ok) << joint.message;
  std::printf(
      "[ gimbal ] tilt bias 0.5 deg, noise-free: joint target error %.3f m, h error %.3f m\n",
      joint.target_error_ned_m.norm(), joint.h_error_m);
  EXPECT_GT(joint.target_error_ned_m.norm() + std::abs(joint.h_error_m), 0.05);
}

// The time offset search takes one fixed mount: for a gimbal it says it did
// not check rather than move the navigation against frozen gimbal angles.
TEST(GimbalSynthetic, TheTimeOffsetCheckSaysItIsNotMadeForAGimbal) {
  const scenes::Scenario s = scenes::LoadScenario(kGimbalTags);
  SyntheticObservationSource source(s, 1, 0);
  const Observations obs = CollectObservations(s, source);
  const NavTimeline nav = SimulateNavigation(scenes::Trajectory(s.flight), s.sensors, 1, 0);
  const TimeOffsetFit fit = FitTimeOffset(s, obs, nav, 0.0);
  EXPECT_FALSE(fit.suggests_offset);
  EXPECT_NE(fit.message.find("not checked"), std::string::npos) << fit.message;
}

// The estimators' noise models take the gimbal's report noise
// (docs/conventions.md, "Gimbal: pan and tilt"). With a good AHRS (0.5 deg)
// and 1 deg of report noise, the case where it matters most, the joint
// ML's NEES over 300 runs is in its chi-square band (the Monte Carlo's own
// 95 % band for 300 runs of 4 dof, [3.69, 4.33]: a mean NEES has a standard
// error of sqrt(8 / 300) = 0.16), and its spread in delta psi and h is the
// CRLB's with the gimbal noise, within 3 standard errors of a 300-run rms
// (1 / sqrt(600) = 4 %). Told the reports are exact
// (estimator.noise_model.sigma_pan_deg = sigma_tilt_deg = 0), the same runs
// give a NEES well above the band: what leaving the gimbal out costs.
TEST(GimbalSynthetic, ReportNoiseInTheModelKeepsTheJointCovarianceConsistent) {
  const std::vector<std::string> noisy = {
      "sensors.sigma_yaw_deg=0.5", "sensors.sigma_pitch_deg=0.5", "sensors.sigma_roll_deg=0.5",
      "camera.gimbal.report.sigma_pan_deg=1", "camera.gimbal.report.sigma_tilt_deg=1"};
  const int runs = 300;
  auto monte_carlo = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> sets = noisy;
    sets.insert(sets.end(), extra.begin(), extra.end());
    MonteCarloOptions o;
    o.runs = runs;
    return RunMonteCarlo(scenes::LoadScenario(kGimbalTags, sets), o);
  };
  const MonteCarloResult modelled = monte_carlo({});
  const MonteCarloResult exact = monte_carlo(
      {"estimator.noise_model.sigma_pan_deg=0", "estimator.noise_model.sigma_tilt_deg=0"});
  const MethodStats* joint = modelled.Find("joint");
  const MethodStats* fused = modelled.Find("joint_fused");
  const MethodStats* unaware = exact.Find("joint");
  ASSERT_TRUE(joint && fused && unaware);
  ASSERT_TRUE(modelled.crlb.ok) << modelled.crlb.message;
  std::printf(
      "[ gimbal ] %d runs, 0.5 deg AHRS, 1 deg report noise: joint NEES (4 dof) %.2f modelled, "
      "%.2f taken as exact, 95%% band [%.2f, %.2f]; joint_fused NEES (3 dof) %.2f [%.2f, %.2f]; "
      "rms / CRLB dpsi %.3f / %.3f deg, h %.3f / %.3f m\n",
      runs, joint->nees.mean, unaware->nees.mean, joint->nees.band.lower, joint->nees.band.upper,
      fused->nees.mean, fused->nees.band.lower, fused->nees.band.upper, joint->yaw_bias_deg.rms,
      modelled.crlb.yaw_bias_sigma_deg, joint->h_m.rms, modelled.crlb.h_sigma_m);
  EXPECT_EQ(joint->succeeded, runs);
  EXPECT_TRUE(joint->nees.consistent) << joint->nees.mean;
  EXPECT_GT(unaware->nees.mean, 1.5 * unaware->nees.band.upper);
  // The fused target's covariance leaves out the correlation of the
  // calibration with the target frames (target_fusion.h), which makes it a
  // little pessimistic with or without a gimbal (2.71 with exact reports);
  // modelled, the report noise does not make it overconfident, taken as
  // exact it does.
  const MethodStats* unaware_fused = exact.Find("joint_fused");
  ASSERT_TRUE(unaware_fused);
  EXPECT_LT(fused->nees.mean, fused->nees.band.upper);
  EXPECT_GT(unaware_fused->nees.mean, 1.5 * unaware_fused->nees.band.upper);
  const double tolerance = 3.0 / std::sqrt(2.0 * runs);
  EXPECT_NEAR(joint->yaw_bias_deg.rms / modelled.crlb.yaw_bias_sigma_deg, 1.0, tolerance);
  EXPECT_NEAR(joint->h_m.rms / modelled.crlb.h_sigma_m, 1.0, tolerance);
}

// The rendered frames against the analytic projection through the REPORTED
// gimbal angles (noise off: no report noise or bias, no image noise): the
// renderer's own tag centre to rounding, and the detected centres and the
// bearings made from them to the detector's accuracy, the bounds `geoloc
// check` holds the detector to on exact drawings (0.1 px rms, 0.3 px max:
// its worst case there is 0.294 px).
TEST(GimbalRendered, TagCentresMatchTheProjectionThroughTheReportedAngles) {
#ifdef GEOLOC_SANITIZE
  GTEST_SKIP() << "rendering under the sanitizers takes too long; the release suite runs this";
#endif
  const scenes::Scenario s = scenes::LoadScenario(
      kGimbalTags, {"camera.gimbal.report.sigma_pan_deg=0", "camera.gimbal.report.sigma_tilt_deg=0",
                    "render.noise.electrons_at_white=0", "render.noise.read_noise_e=0",
                    "render.spp=16", "camera.frame_rate_hz=0.75"});
  RenderedObservationSource source(s, 1, 0);
  const Observations obs = CollectObservations(s, source);
  const scenes::CameraModel camera(s.camera.intrinsics);
  // The drawn tag lies kTagLiftM above its down_m (scene_mesh.h).
  const Eigen::Vector3d lift(0.0, 0.0, -renderer::kTagLiftM);
  double max_render_px = 0.0, max_detect_px = 0.0, max_bearing_px = 0.0;
  double sum_sq_detect = 0.0, sum_sq_bearing = 0.0;
  int detected = 0;
  size_t goi_next = 0, target_next = 0;
  for (const FrameObservation& f : obs.frames) {
    ASSERT_TRUE(f.gimbal_reported);
    const geometry::Rigid3d nav_from_camera =
        scenes::NavFromCamera(f.truth, scenes::BodyFromGimbal(*f.gimbal_reported));
    for (const auto& [sighting, p_in_nav, bearings, next] :
         {std::tuple<const PointSighting*, Eigen::Vector3d, const std::vector<estimator::Bearing>*,
                     size_t*>{&f.goi, s.goi.p_in_nav + lift, &obs.goi_bearings, &goi_next},
          {&f.target, s.target.p_in_nav + lift, &obs.target_bearings, &target_next}}) {
      const auto px = scenes::ProjectFromNav(camera, nav_from_camera, p_in_nav);
      ASSERT_TRUE(px);
      if (sighting->in_view) {
        max_render_px = std::max(max_render_px, (sighting->truth_px - *px).norm());
      }
      if (!sighting->detected) continue;
      ++detected;
      const double e = (sighting->measured_px - *px).norm();
      max_detect_px = std::max(max_detect_px, e);
      sum_sq_detect += e * e;
      // The bearing the estimator gets, in pixels of the focal length.
      const Eigen::Vector3d p_in_camera = nav_from_camera.InverseApply(p_in_nav);
      const Eigen::Vector2d xy = p_in_camera.head<2>() / p_in_camera.z();
      const estimator::Bearing& b = (*bearings)[(*next)++];
      const Eigen::Vector2d d = b.xy_image - xy;
      const double eb =
          std::hypot(d.x() * s.camera.intrinsics.fx_px, d.y() * s.camera.intrinsics.fy_px);
      max_bearing_px = std::max(max_bearing_px, eb);
      sum_sq_bearing += eb * eb;
    }
  }
  ASSERT_GT(detected, obs.frames_flown);  // both tags in most frames
  const double rms_detect = std::sqrt(sum_sq_detect / detected);
  const double rms_bearing = std::sqrt(sum_sq_bearing / detected);
  std::printf(
      "[ gimbal ] %d frames, %d detections: renderer centre vs analytic max %.2e px; detected "
      "vs analytic rms %.4f px, max %.4f px; bearings rms %.4f px, max %.4f px\n",
      obs.frames_flown, detected, max_render_px, rms_detect, max_detect_px, rms_bearing,
      max_bearing_px);
  EXPECT_LT(max_render_px, 1e-6);
  EXPECT_LT(rms_detect, 0.1);
  EXPECT_LT(max_detect_px, 0.3);
  EXPECT_LT(rms_bearing, 0.1);
  EXPECT_LT(max_bearing_px, 0.3);
}

}  // namespace
}  // namespace geoloc::harness
