#pragma once
// Truth trajectories: a straight line or a circular arc at constant altitude
// and speed, level flight, the body x axis along the track (docs/conventions.md).
#include <Eigen/Core>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

struct TruthPose {
  double time_s = 0.0;                                 // seconds from the start
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // UAV position, NED metres
  Eigen::Vector3d v_in_nav = Eigen::Vector3d::Zero();  // UAV velocity, NED metres/second
  double yaw_rad = 0.0;    // heading, radians clockwise from north (ZYX Euler, C_b^n)
  double pitch_rad = 0.0;  // radians, nose up positive
  double roll_rad = 0.0;   // radians, right wing down positive
};

class Trajectory {
 public:
  // `flight` must pass Scenario::Check().
  explicit Trajectory(const FlightSpec& flight);

  double duration_s() const { return duration_s_; }
  // Truth pose at time t, clamped to [0, duration_s()].
  TruthPose At(double time_s) const;

 private:
  FlightSpec flight_;
  double duration_s_ = 0.0;
};

}  // namespace geoloc::scenes
