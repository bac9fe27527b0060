// `path: orbit`: a loiter about a point, one arc of the flight path flown
// for flight.orbit.turns circles or flight.orbit.duration_s seconds, level at
// flight.altitude_m and flight.speed_mps. Unlike `arc` (the paper's loiter,
// kept as it was) it is held to the bank limit: a coordinated level turn at
// ground speed v and bank phi has radius v^2 / (g tan phi), so no orbit
// tighter than that at flight.bank_limit_deg can be flown.
#include <cmath>
#include <sstream>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/flight_path.h"

namespace geoloc::scenes {

FlightPathOrProblem BuildOrbitPath(const FlightSpec& flight) {
  const OrbitPath& orbit = flight.orbit;
  FlightPathOrProblem out;
  const double min_radius_m =
      CoordinatedTurnRadius(flight.speed_mps, geometry::DegToRad(flight.bank_limit_deg));
  if (orbit.radius_m < min_radius_m) {
    std::ostringstream m;
    m.precision(6);
    m << "flight.orbit.radius_m (" << orbit.radius_m << " m) is tighter than the " << min_radius_m
      << " m turn radius at flight.speed_mps " << flight.speed_mps
      << " m/s and flight.bank_limit_deg " << flight.bank_limit_deg
      << " (r = v^2 / (g tan(bank))); widen the orbit, fly slower or raise the bank limit";
    out.problem = m.str();
    return out;
  }
  out.path.segments.push_back(LevelArcSegment(
      flight, orbit.center_north_m, orbit.center_east_m, orbit.radius_m, orbit.start_angle_deg,
      orbit.direction,
      orbit.turns > 0.0 ? orbit.radius_m * (2.0 * M_PI * orbit.turns) / flight.speed_mps
                        : orbit.duration_s));
  return out;
}

}  // namespace geoloc::scenes
