#include "geoloc/scenes/trajectory.h"

#include <algorithm>
#include <cmath>

#include "geoloc/geometry/rotation.h"

namespace geoloc::scenes {

Trajectory::Trajectory(const FlightSpec& flight) : flight_(flight) {
  if (flight_.path == PathKind::kLine) {
    duration_s_ = flight_.line.length_m / flight_.speed_mps;
  } else {
    duration_s_ =
        flight_.arc.radius_m * geometry::DegToRad(flight_.arc.sweep_deg) / flight_.speed_mps;
  }
}

TruthPose Trajectory::At(double time_s) const {
  const double t = std::clamp(time_s, 0.0, duration_s_);
  const double speed = flight_.speed_mps;
  TruthPose pose;
  pose.time_s = t;
  pose.pitch_rad = 0.0;
  pose.roll_rad = 0.0;
  if (flight_.path == PathKind::kLine) {
    const double heading = geometry::DegToRad(flight_.line.heading_deg);
    const Eigen::Vector3d direction(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Vector3d start(flight_.line.start_north_m, flight_.line.start_east_m,
                                -flight_.altitude_m);
    pose.p_in_nav = start + speed * t * direction;
    pose.v_in_nav = speed * direction;
    pose.yaw_rad = geometry::WrapAngle(heading);
  } else {
    const ArcPath& arc = flight_.arc;
    // Bearing of the UAV from the centre grows clockwise (seen from above,
    // north towards east) for a clockwise orbit.
    const double sense = arc.direction == ArcDirection::kClockwise ? 1.0 : -1.0;
    const double alpha =
        geometry::DegToRad(arc.start_angle_deg) + sense * (speed / arc.radius_m) * t;
    const double c = std::cos(alpha);
    const double s = std::sin(alpha);
    pose.p_in_nav = Eigen::Vector3d(arc.center_north_m + arc.radius_m * c,
                                    arc.center_east_m + arc.radius_m * s, -flight_.altitude_m);
    pose.v_in_nav = sense * speed * Eigen::Vector3d(-s, c, 0.0);
    pose.yaw_rad = geometry::WrapAngle(alpha + sense * 0.5 * M_PI);
  }
  return pose;
}

}  // namespace geoloc::scenes
