#include "geoloc/scenes/geodetic.h"

#include <GeographicLib/LocalCartesian.hpp>

namespace geoloc::scenes {

Wgs84 Wgs84FromNed(const GeodeticOrigin& o, const Eigen::Vector3d& p) {
  const GeographicLib::LocalCartesian local(o.latitude_deg, o.longitude_deg, o.height_m);
  Wgs84 w;
  local.Reverse(/*east=*/p.y(), /*north=*/p.x(), /*up=*/-p.z(), w.latitude_deg, w.longitude_deg,
                w.height_m);
  return w;
}

Eigen::Vector3d NedFromWgs84(const GeodeticOrigin& o, const Wgs84& w) {
  const GeographicLib::LocalCartesian local(o.latitude_deg, o.longitude_deg, o.height_m);
  double east = 0, north = 0, up = 0;
  local.Forward(w.latitude_deg, w.longitude_deg, w.height_m, east, north, up);
  return {north, east, -up};
}

}  // namespace geoloc::scenes
