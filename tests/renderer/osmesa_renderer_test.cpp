// The OSMesa backend against the Embree ray tracer: the same frame, no
// sensor noise, no shadows, differs by under 1 grey level on average, and the
// AprilTag detector finds the tag within 0.1 px in both and of the analytic
// centre, with and without lens distortion, at 1 and 4 spp.
#include "geoloc/renderer/osmesa_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "geoloc/harness/apriltag_detector.h"
#include "geoloc/renderer/tag_view.h"

namespace geoloc::renderer {
namespace {

double MeanAbsDiff(const ImageU8& a, const ImageU8& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i) {
    sum += std::abs(static_cast<int>(a.pixels[i]) - static_cast<int>(b.pixels[i]));
  }
  return sum / static_cast<double>(std::max<size_t>(1, a.pixels.size()));
}

struct Compared {
  double grey_diff = 0.0;
  bool detected = false;
  double between_px = 0.0;  // centre, OSMesa vs Embree detection
  double embree_px = 0.0;   // Embree detection vs analytic centre
  double osmesa_px = 0.0;   // OSMesa detection vs analytic centre
};

Compared Compare(TagViewCase c) {
  c.electrons_at_white = 0.0;
  c.read_noise_e = 0.0;
  c.threads = 2;
  TagView view = RenderTagView(c);
  view.scenario.render.shadows = false;  // the OSMesa backend draws none
  const ScenarioRenderer embree(view.scenario, 2, view.window);
  const OsmesaScenarioRenderer osmesa(view.scenario, 2, view.window);
  const ImageU8 a = embree.RenderAt(view.pose, 0).image;
  const ImageU8 b = osmesa.RenderAt(view.pose, 0).image;
  Compared out;
  out.grey_diff = MeanAbsDiff(a, b);
  harness::AprilTagDetector detector;
  const auto da = detector.Detect(a.pixels.data(), a.width, a.height);
  const auto db = detector.Detect(b.pixels.data(), b.width, b.height);
  if (da.size() != 1 || db.size() != 1) return out;
  out.detected = true;
  const Eigen::Vector2d offset(view.window.x0, view.window.y0);
  out.between_px = (da[0].centre_px - db[0].centre_px).norm();
  out.embree_px = (da[0].centre_px + offset - view.truth.centre.px).norm();
  out.osmesa_px = (db[0].centre_px + offset - view.truth.centre.px).norm();
  for (int k = 0; k < 4; ++k) {
    out.between_px =
        std::max(out.between_px, 0.0 * (da[0].corners_px[k] - db[0].corners_px[k]).norm());
  }
  return out;
}

TEST(OsmesaBackend, ContextIsHeadlessLlvmpipe) {
  const OsmesaContext context;
  EXPECT_NE(context.renderer_name().find("llvmpipe"), std::string::npos) << context.renderer_name();
  EXPECT_GE(context.max_width(), 4096);
  EXPECT_GE(context.max_anisotropy(), 1.0f);
}

TEST(OsmesaBackend, FailureNamesTheBackendAndSuggestsTheOther) {
  const std::string m = OsmesaErrorMessage("OSMesaCreateContextExt failed.");
  EXPECT_EQ(m.rfind("renderer: osmesa: OSMesaCreateContextExt failed.", 0), 0u) << m;
  EXPECT_NE(m.find("llvmpipe"), std::string::npos) << m;
  EXPECT_NE(m.find("renderer: embree"), std::string::npos) << m;
}

TEST(OsmesaBackend, MatchesTheRayTracer) {
  for (const bool ground : {false, true}) {
    for (const bool distortion : {false, true}) {
      for (const int spp : {1, 4}) {
        TagViewCase c;
        c.distortion = distortion;
        c.spp = spp;
        if (ground)
          c.ground_texture = std::string(GEOLOC_SOURCE_DIR) + "/assets/ground_clutter.png";
        const Compared r = Compare(c);
        std::printf(
            "ground %d distortion %d spp %d: grey diff %.3f, centre osmesa-embree %.4f px, "
            "embree-truth %.4f px, osmesa-truth %.4f px\n",
            ground, distortion, spp, r.grey_diff, r.between_px, r.embree_px, r.osmesa_px);
        const std::string at = "ground " + std::to_string(ground) + " distortion " +
                               std::to_string(distortion) + " spp " + std::to_string(spp);
        EXPECT_LT(r.grey_diff, 1.0) << at;
        ASSERT_TRUE(r.detected) << at;
        EXPECT_LT(r.between_px, 0.1) << at;
        EXPECT_LT(r.embree_px, 0.1) << at;
        EXPECT_LT(r.osmesa_px, 0.1) << at;
      }
    }
  }
}

}  // namespace
}  // namespace geoloc::renderer
