#pragma once
// One synthetic run (no rendering): fly the scenario's trajectory, project
// the GOI and the target through the camera model at the truth poses, add
// sensor and pixel noise, calibrate (delta psi, h) and locate the target
// with the paper's method and with the usual approach, and score both.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// The bearings and truth of one run, before any estimation.
struct SyntheticObservations {
  std::vector<estimator::Bearing> goi_bearings;  // every frame with the GOI in view
  int frames = 0;                                // camera frames flown
  bool target_in_view = false;
  estimator::Bearing target_bearing;  // at the shot frame
  double target_shot_time_s = 0.0;    // frame time nearest to target.shot_time_s
};

SyntheticObservations ObserveSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                                       std::uint64_t run_index);

struct MethodOutcome {
  bool ok = false;
  std::string reason;   // snake_case failure cause ("" when ok)
  std::string message;  // human-readable failure
};

struct SyntheticRunResult {
  std::uint64_t run_index = 0;
  int goi_bearings = 0;
  MethodOutcome usual;
  MethodOutcome paper;
  // Usual approach (Table II): target error, NED metres.
  Eigen::Vector3d usual_error_ned_m = Eigen::Vector3d::Zero();
  // Paper's method: calibration and target (Tables III-V).
  estimator::CalibrationResult calibration;
  Eigen::Vector3d paper_target_in_nav = Eigen::Vector3d::Zero();
  Eigen::Vector3d paper_error_ned_m = Eigen::Vector3d::Zero();
  double h_error_m = 0.0;           // h hat - h
  double yaw_bias_error_deg = 0.0;  // delta psi hat - delta psi
};

SyntheticRunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                                std::uint64_t run_index);

}  // namespace geoloc::harness
