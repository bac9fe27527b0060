#pragma once
// Local NED <-> WGS84, through GeographicLib's LocalCartesian (which is ENU:
// the axes are swapped here, once).
#include <Eigen/Core>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

struct Wgs84 {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  // ellipsoidal
};

Wgs84 Wgs84FromNed(const GeodeticOrigin& origin, const Eigen::Vector3d& p_in_nav);
Eigen::Vector3d NedFromWgs84(const GeodeticOrigin& origin, const Wgs84& point);

}  // namespace geoloc::scenes
