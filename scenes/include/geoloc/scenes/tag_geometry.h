#pragma once
// Where a flat tag of world.tags lies (docs/scenario-format.md): the printed
// image's right (+x) and down (+y) axes on the ground, east and south at
// yaw 0, turned clockwise by yaw_deg seen from above; the border square's
// corners in AprilTag's detection order. The renderer draws tags with these
// and `scenario check` sizes them with the same.
#include <Eigen/Core>
#include <array>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

struct TagAxes {
  Eigen::Vector3d right_in_nav;  // unit, the printed image's +x
  Eigen::Vector3d down_in_nav;   // unit, the printed image's +y (towards its bottom edge)
};

TagAxes TagAxesInNav(double yaw_deg);

// The border square (edge tag.size_m, the detected quad) about
// `centre_in_nav`, at centre + size_m / 2 * (x right + y down) for (x, y) =
// (-1, 1), (1, 1), (1, -1), (-1, -1): the printed bottom-left, bottom-right,
// top-right and top-left corners, AprilTag's p[0..3].
std::array<Eigen::Vector3d, 4> TagCorners(const TagSpec& tag, const Eigen::Vector3d& centre_in_nav);

}  // namespace geoloc::scenes
