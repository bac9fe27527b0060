#pragma once
// A one-tag test scene at a chosen viewing geometry, for checking that the
// detector's tag positions agree with the analytic ones (tests, bench). The
// camera's focal length is chosen so that the tag's black square spans about
// `tag_px` pixels, the tag is seen at normalised image position `offset`
// (where the distortion is strong), and only a window around it is rendered.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "geoloc/renderer/embree_frame_renderer.h"

namespace geoloc::renderer {

struct TagViewCase {
  double depression_deg = 45.0;  // line of sight below the horizontal, degrees
  double slant_range_m = 60.0;   // camera to tag centre, metres
  double tag_size_m = 1.0;       // black square edge, metres
  bool distortion = false;       // OpenCV distortion k1 -0.15, k2 0.05, p1 1e-3, p2 -1.5e-3
  int spp = 4;                   // samples per pixel (square number)
  double azimuth_deg = 20.0;     // line of sight, degrees clockwise from north
  double tag_yaw_deg = 10.0;     // tag rotation, degrees
  double tag_px = 44.0;          // black square width on the image, pixels (sets the focal length)
  Eigen::Vector2d offset = Eigen::Vector2d(0.22, 0.15);  // tag's normalised image position
  std::string family = "tag36h11";
  int id = 7;
  std::string ground_texture;           // image file for the ground ("" = uniform)
  double electrons_at_white = 20000.0;  // development shot noise (0 = none)
  double read_noise_e = 5.0;            // development read noise, electrons rms
  double gamma = 1.0;                   // development gamma
  std::uint64_t seed = 1;
  int threads = 1;
};

struct TagView {
  scenes::Scenario scenario;  // the code-built scenario
  geometry::Rigid3d nav_from_camera;
  PixelWindow window;   // rendered part of the image
  ImageU8 image;        // the window's pixels
  TagProjection truth;  // analytic pixels, full-image coordinates
};

TagView RenderTagView(const TagViewCase& c);

}  // namespace geoloc::renderer
