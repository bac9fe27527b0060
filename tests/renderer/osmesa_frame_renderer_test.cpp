// The OSMesa backend against the Embree ray tracer: the same frame, no
// sensor noise, differs by under 1 grey level on average, and the
// AprilTag detector finds the tag within 0.1 px in both and of the analytic
// centre, with and without lens distortion, at 1 and 4 spp.
#include "geoloc/renderer/osmesa_frame_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "geoloc/harness/imaging/tag_grid_check.h"
#include "geoloc/renderer/osmesa_context.h"
#include "geoloc/renderer/tag_view.h"
#include "geoloc/scenes/scenario_loader.h"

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

// Sun shadows: the OSMesa backend's shadow map against the ray tracer's
// occlusion rays, on the bundled scenario with the crate and its shadow in
// view (frame 70), no sensor noise. The shadowed pixels (darker than the
// shadow-free image of the same backend) agree but for the edges, and the
// whole images stay within the backends' usual grey difference.
TEST(OsmesaBackend, ShadowsMatchTheRayTracer) {
  const scenes::Scenario s = scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
      {"render.spp=4", "render.noise.electrons_at_white=0", "render.noise.read_noise_e=0"});
  scenes::Scenario unlit = s;
  unlit.render.shadows = false;
  const EmbreeFrameRenderer embree(s, 2), embree_unlit(unlit, 2);
  const OsmesaFrameRenderer osmesa(s, 2), osmesa_unlit(unlit, 2);
  ASSERT_TRUE(osmesa.draws_shadows());
  EXPECT_FALSE(osmesa_unlit.draws_shadows());
  const int frame = 70;
  const ImageU8 a = embree.Render(frame).image, a0 = embree_unlit.Render(frame).image;
  const ImageU8 b = osmesa.Render(frame).image, b0 = osmesa_unlit.Render(frame).image;
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  int in_a = 0, in_b = 0, both = 0;
  double diff = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const bool sa = a.pixels[i] + 10 < a0.pixels[i];
    const bool sb = b.pixels[i] + 10 < b0.pixels[i];
    in_a += sa;
    in_b += sb;
    both += sa && sb;
    diff += std::abs(static_cast<int>(a.pixels[i]) - static_cast<int>(b.pixels[i]));
  }
  diff /= static_cast<double>(a.pixels.size());
  std::printf("shadow pixels: embree %d, osmesa %d, both %d; mean grey difference %.3f\n", in_a,
              in_b, both, diff);
  EXPECT_GT(in_a, 150);  // the crate's shadow is in view
  EXPECT_GT(static_cast<double>(both) / std::max(in_a, in_b), 0.9);  // intersection over the larger
  EXPECT_LT(diff, 1.0);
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
