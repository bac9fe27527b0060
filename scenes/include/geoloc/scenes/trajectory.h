#pragma once
// Truth trajectories: the flight path (flight_path.h: a line, an arc, an
// orbit or waypoint legs with fillet turns) with the attitude that follows
// it (docs/conventions.md): yaw along the air velocity (the track when there
// is no wind, off it by the crab angle when there is), pitch the
// flight-path angle, roll the coordinated-turn bank atan(v^2 / (g r)) in
// turns when flight.bank is on, plus the seeded jitter of flight.jitter.
#include <Eigen/Core>
#include <memory>

#include "geoloc/scenes/attitude_jitter.h"
#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

struct TruthPose {
  double time_s = 0.0;                                 // seconds from the start
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // UAV position, NED metres
  Eigen::Vector3d v_in_nav = Eigen::Vector3d::Zero();  // UAV ground velocity, NED metres/second
  double yaw_rad = 0.0;    // heading, radians clockwise from north (ZYX Euler, C_b^n)
  double pitch_rad = 0.0;  // radians, nose up positive
  double roll_rad = 0.0;   // radians, right wing down positive
};

class Trajectory {
 public:
  // `flight` must pass Scenario::Check() (std::invalid_argument naming the
  // problem otherwise).
  explicit Trajectory(const FlightSpec& flight);

  double duration_s() const { return path_.duration_s(); }
  const FlightPath& path() const { return path_; }
  // Truth pose at time t, clamped to [0, duration_s()].
  TruthPose At(double time_s) const;

 private:
  FlightSpec flight_;
  FlightPath path_;
  AttitudeJitter jitter_;
};

}  // namespace geoloc::scenes
