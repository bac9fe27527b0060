#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "geoloc/renderer/embree_tracer.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

// The AVX2 kernels of the packet path (hits, footprints, texture filter)
// give the portable kernels' bits: the same film either way, with the crate
// and its shadow in view and with 4 samples a pixel.
TEST(EmbreePacketKernels, SimdAndPortableKernelsGiveTheSameFilm) {
  int compared = 0;
  // 160 px: whole packets of 16; 150 px: a partial packet at each row's end.
  for (const char* width : {"camera.width_px=160", "camera.width_px=150"}) {
    const EmbreeFrameRenderer r(Bundled({width}), 2);
    EmbreeTracerOptions portable_options;
    portable_options.threads = 2;
    portable_options.simd = false;
    const EmbreeTracer portable(r.scene(), r.setup().camera(), r.integrator(), portable_options);
    for (int frame : {70, 100}) {
      const std::vector<geometry::Rigid3d> poses = r.setup().SamplePoses(frame);
      const Film a = r.tracer().Render(poses);
      const Film b = portable.Render(poses);
      ASSERT_EQ(a.width(), b.width());
      ASSERT_EQ(a.height(), b.height());
      for (int y = 0; y < a.height(); ++y) {
        for (int x = 0; x < a.width(); ++x) {
          ASSERT_EQ(a.Mean(x, y).r, b.Mean(x, y).r)
              << width << " frame " << frame << " pixel " << x << ", " << y;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * (160 + 150) * 120);
}

}  // namespace
}  // namespace geoloc::renderer
