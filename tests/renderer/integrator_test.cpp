#include "geoloc/renderer/integrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

// Shadow rays go only to what can cast a shadow, and only where the ray
// towards the sun meets its bounds: the image must equal the one traced
// against the whole scene (a shadow offset under kTagLiftM turns the culling
// off), the crate's shadow included.
TEST(Integrator, CulledShadowRaysGiveTheSameImage) {
  const scenes::Scenario s =
      Bundled({"render.spp=1", "camera.width_px=320", "camera.height_px=240"});
  const EmbreeFrameRenderer r(s, 2);
  ASSERT_NE(r.scene().shadow_scene(), nullptr);  // the crate
  SunSkyOptions culled = SunSkyOptionsFor(s.render);
  SunSkyOptions full = culled;
  full.shadow_offset_m = 0.5 * kTagLiftM;
  SunSkyOptions none = culled;
  none.shadows = false;
  const std::vector<geometry::Rigid3d> poses = r.setup().SamplePoses(70);  // the crate ahead
  const auto film = [&](const SunSkyOptions& o) {
    const SunSkyIntegrator integrator(o);
    return EmbreeTracer(r.scene(), r.setup().camera(), integrator, EmbreeTracerOptions{2})
        .Render(poses);
  };
  const Film a = film(culled), b = film(full), c = film(none);
  int differ = 0, shadowed = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      differ += std::abs(a.Mean(x, y).r - b.Mean(x, y).r) > 1e-4f;
      shadowed += a.Mean(x, y).r < c.Mean(x, y).r - 1e-3f;
    }
  }
  EXPECT_GT(shadowed, 20);                           // the crate's shadow is there
  EXPECT_LE(differ, a.width() * a.height() / 1000);  // shadow-edge pixels at most
  scenes::Scenario flat = s;
  flat.world.models.clear();
  EXPECT_EQ(EmbreeFrameRenderer(flat, 1).scene().shadow_scene(), nullptr);
  EXPECT_FALSE(BuildSceneMesh(flat).any_shadow_caster());
  EXPECT_TRUE(BuildSceneMesh(s).any_shadow_caster());
}

}  // namespace
}  // namespace geoloc::renderer
