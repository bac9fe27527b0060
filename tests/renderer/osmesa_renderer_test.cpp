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

#include "geoloc/harness/tag_grid_check.h"
#include "geoloc/renderer/osmesa_context.h"
#include "geoloc/renderer/tag_view.h"

namespace geoloc::renderer {
namespace {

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

// The real failure path: OSMesa refuses a colour format it does not know,
// as it refuses a context when no driver loads.
TEST(OsmesaBackend, ContextFailureIsAClearError) {
  try {
    const OsmesaContext context(0, /*format=*/0x7FFF);
    FAIL() << "OSMesa made a context with an unknown format";
  } catch (const OsmesaError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("renderer: osmesa: OSMesaCreateContextExt(format 32767", 0), 0u) << m;
    EXPECT_NE(m.find("renderer: embree"), std::string::npos) << m;
  }
  // A good context can still be made afterwards.
  EXPECT_NO_THROW(OsmesaContext());
}

TEST(OsmesaBackend, MatchesTheRayTracer) {
  harness::AprilTagDetector detector;
  for (const bool ground : {false, true}) {
    for (const bool distortion : {false, true}) {
      for (const int spp : {1, 4}) {
        TagViewCase c;
        c.distortion = distortion;
        c.spp = spp;
        if (ground)
          c.ground_texture = std::string(GEOLOC_SOURCE_DIR) + "/assets/ground_clutter.png";
        harness::TagCheckOptions options;
        options.both_backends = true;
        options.noise = false;
        options.threads = 2;
        const harness::TagCheckResult r = harness::CheckTagView(c, options, detector);
        std::printf(
            "ground %d distortion %d spp %d: grey diff %.3f, centre osmesa-embree %.4f px, "
            "embree-truth %.4f px, osmesa-truth %.4f px\n",
            ground, distortion, spp, r.grey_diff, r.between_px, r.embree_centre_px,
            r.osmesa_centre_px);
        const std::string at = "ground " + std::to_string(ground) + " distortion " +
                               std::to_string(distortion) + " spp " + std::to_string(spp);
        EXPECT_LT(r.grey_diff, 1.0) << at;
        ASSERT_TRUE(r.embree_detected && r.osmesa_detected) << at;
        EXPECT_LT(r.between_px, 0.1) << at;
        EXPECT_LT(r.embree_centre_px, 0.1) << at;
        EXPECT_LT(r.osmesa_centre_px, 0.1) << at;
      }
    }
  }
}

}  // namespace
}  // namespace geoloc::renderer
