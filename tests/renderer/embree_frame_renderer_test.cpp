#include "geoloc/renderer/embree_frame_renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <filesystem>
#include <string>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/renderer/image_io.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

TEST(EmbreeFrameRenderer, SameSeedSameBytesWithOneAndTwoThreads) {
  const scenes::Scenario s = Bundled({"render.motion_blur=true", "render.exposure_time_s=0.02"});
  const std::string dir = TempDir("determinism");
  std::string bytes[2];
  for (int threads : {1, 2}) {
    const EmbreeFrameRenderer r(s, threads);
    const RenderedFrame frame = r.Render(110);
    const std::string path = dir + "/t" + std::to_string(threads) + ".png";
    WritePng(path, frame.image);
    bytes[threads - 1] = Slurp(path);
  }
  EXPECT_FALSE(bytes[0].empty());
  EXPECT_EQ(bytes[0], bytes[1]);
  // Another seed gives other noise.
  const EmbreeFrameRenderer other(Bundled({"render.seed=2"}), 2);
  const EmbreeFrameRenderer same(Bundled(), 2);
  EXPECT_NE(other.Render(110).image.pixels, same.Render(110).image.pixels);
  std::filesystem::remove_all(dir);
}

TEST(EmbreeFrameRenderer, DetectsTheBundledScenariosTagsWhereTheSidecarSaysTheyAre) {
  const scenes::Scenario s = Bundled({"camera.width_px=640", "camera.height_px=480"});
  const EmbreeFrameRenderer r(s, 2);
  harness::AprilTagDetectorOptions o;
  o.families = {"tag36h11", "tag25h9"};
  harness::AprilTagDetector detector(o);
  int matched = 0;
  for (int k : {10, 60, 110}) {
    const RenderedFrame f = r.Render(k);
    const auto found = detector.Detect(f.image.pixels.data(), f.image.width, f.image.height);
    for (const auto& d : found) {
      for (const TagInstance& t : r.mesh().tags) {
        if (t.spec.id != d.id || t.spec.family != d.family) continue;
        const TagProjection p = ProjectTag(r.camera_model(), f.nav_from_camera, t);
        ASSERT_TRUE(p.in_view) << "frame " << k << " tag " << t.index;
        EXPECT_LT((d.centre_px - p.centre.px).norm(), 0.3) << "frame " << k << " tag " << t.index;
        ++matched;
      }
    }
  }
  EXPECT_GE(matched, 2);
}

// Tracing runs flush-to-zero (Embree asks for it), and TBB may trace on the
// calling thread: the caller's floating-point mode must be as it was after,
// or a denormal it later prints or computes becomes 0.
TEST(EmbreeFrameRenderer, LeavesTheCallersFloatingPointModeAlone) {
  const unsigned int before = _mm_getcsr();
  ASSERT_EQ(before & (_MM_FLUSH_ZERO_MASK | _MM_DENORMALS_ZERO_MASK), 0u);
  const EmbreeFrameRenderer r(Bundled(), 1);  // one thread: every task runs here
  (void)r.Render(10);
  (void)r.tracer().TraceOnly(r.setup().FramePose(10), true);
  EXPECT_EQ(_mm_getcsr(), before);
  volatile double smallest = 4.9406564584124654e-324;  // the smallest denormal
  EXPECT_GT(smallest * 1.0, 0.0);
}

}  // namespace
}  // namespace geoloc::renderer
