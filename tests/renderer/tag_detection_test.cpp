// The renderer's acceptance for the detector: a tag rendered at known poses
// is detected by the AprilTag library where the camera model puts it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/renderer/tag_view.h"

namespace geoloc::renderer {
namespace {

std::string GroundTexture() {
  return std::string(GEOLOC_SOURCE_DIR) + "/assets/ground_clutter.png";
}

struct Errors {
  int cases = 0;
  int detected = 0;
  double centre_sq = 0.0, centre_max = 0.0;
  int centre_n = 0;
  double corner_sq = 0.0, corner_max = 0.0;
  int corner_n = 0;
  double CentreRms() const { return std::sqrt(centre_sq / std::max(1, centre_n)); }
  double CornerRms() const { return std::sqrt(corner_sq / std::max(1, corner_n)); }
};

// Renders the case, detects, and adds the errors; false when not detected.
bool Measure(const TagViewCase& c, Errors* e, std::string* why) {
  const TagView view = RenderTagView(c);
  harness::AprilTagDetector detector;
  const auto found = detector.Detect(view.image.pixels.data(), view.image.width, view.image.height);
  ++e->cases;
  if (found.size() != 1 || found[0].id != c.id) {
    *why = "detections: " + std::to_string(found.size());
    return false;
  }
  ++e->detected;
  const Eigen::Vector2d offset(view.window.x0, view.window.y0);
  const double dc = (found[0].centre_px + offset - view.truth.centre.px).norm();
  e->centre_sq += dc * dc;
  e->centre_max = std::max(e->centre_max, dc);
  ++e->centre_n;
  for (int k = 0; k < 4; ++k) {
    const double d = (found[0].corners_px[k] + offset - view.truth.corners[k].px).norm();
    e->corner_sq += d * d;
    e->corner_max = std::max(e->corner_max, d);
    ++e->corner_n;
  }
  return true;
}

TEST(TagDetection, DetectedWhereTheCameraModelPutsIt) {
  Errors e;
  for (double depression : {30.0, 60.0}) {
    for (double range : {30.0, 120.0}) {
      for (double size : {0.5, 2.0}) {
        for (bool distortion : {false, true}) {
          for (int spp : {1, 4}) {
            TagViewCase c;
            c.depression_deg = depression;
            c.slant_range_m = range;
            c.tag_size_m = size;
            c.distortion = distortion;
            c.spp = spp;
            c.ground_texture = GroundTexture();
            c.tag_yaw_deg = 10.0 + depression + range;
            c.seed = static_cast<std::uint64_t>(e.cases + 1);
            std::string why;
            EXPECT_TRUE(Measure(c, &e, &why))
                << "depression " << depression << " range " << range << " size " << size
                << " distortion " << distortion << " spp " << spp << ": " << why;
          }
        }
      }
    }
  }
  std::printf("cases %d detected %d centre rms %.4f max %.4f corner rms %.4f max %.4f px\n",
              e.cases, e.detected, e.CentreRms(), e.centre_max, e.CornerRms(), e.corner_max);
  EXPECT_EQ(e.detected, e.cases);
  EXPECT_LT(e.CentreRms(), 0.1);
  EXPECT_LT(e.centre_max, 0.3);
  EXPECT_LT(e.CornerRms(), 0.3);
}

// A gamma-encoded sensor (2.2) shrinks the detected quad: blurred edges cross
// the detector's threshold inside the true edge. The centre is unmoved.
TEST(TagDetection, GammaEncodingShrinksTheQuadButNotTheCentre) {
  Errors linear, encoded;
  for (double gamma : {1.0, 2.2}) {
    for (double depression : {30.0, 60.0}) {
      TagViewCase c;
      c.depression_deg = depression;
      c.gamma = gamma;
      c.ground_texture = GroundTexture();
      std::string why;
      EXPECT_TRUE(Measure(c, gamma == 1.0 ? &linear : &encoded, &why)) << why;
    }
  }
  EXPECT_LT(encoded.CentreRms(), 0.1);
  EXPECT_GT(encoded.CornerRms(), linear.CornerRms());
}

}  // namespace
}  // namespace geoloc::renderer
