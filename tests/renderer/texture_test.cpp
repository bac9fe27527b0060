#include "geoloc/renderer/texture.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

TEST(Texture, FootprintFilteringAveragesAtRange) {
  // A 64 x 64 checkerboard of 1-texel squares: a footprint of many texels sees the mean.
  std::vector<Rgb> texels(64 * 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) texels[y * 64 + x] = Rgb(((x + y) % 2) ? 1.0f : 0.0f);
  }
  const MipTexture t(64, 64, texels, TextureWrap::kRepeat);
  EXPECT_EQ(t.level_count(), 7);
  for (float u : {0.1f, 0.37f, 0.8f}) {
    EXPECT_NEAR(t.Sample(u, 0.3f, 8.0f / 64, 0.0f, 0.0f, 8.0f / 64).r, 0.5f, 1e-3);
    // Anisotropic: long along u, 1.5 texels along v (this Nyquist-rate checker is the
    // worst case for the -0.5 level-of-detail bias).
    EXPECT_NEAR(t.Sample(u, 0.3f, 16.0f / 64, 0.0f, 0.0f, 1.5f / 64).r, 0.5f, 0.1);
  }
  // A tiny footprint sees the texel itself.
  EXPECT_NEAR(t.Sample((3 + 0.5f) / 64, (4 + 0.5f) / 64, 1e-4f, 0, 0, 1e-4f).r, 1.0f, 1e-4);
}

// The packet filter is the scalar filter, lane by lane, and its AVX2 and
// portable kernels agree to the bit: random footprints
// (isotropic to beyond the anisotropy cap, some degenerate), coordinates far
// outside [0, 1], both wrap modes and a non-power-of-two texture.
TEST(Texture, SampleGreyMatchesSampleLaneByLane) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{64, 32}, std::pair{48, 40}}) {
    std::vector<float> grey(static_cast<size_t>(w) * h);
    for (float& g : grey) g = unit(rng);
    for (TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClamp}) {
      const MipTexture t(w, h, grey, wrap);
      int compared = 0;
      for (int packet = 0; packet < 200; ++packet) {
        TextureLanes lanes;
        for (int l = 0; l < kTextureLanes; ++l) {
          lanes.u[l] = 6.0f * unit(rng) - 3.0f;
          lanes.v[l] = 6.0f * unit(rng) - 3.0f;
          const float scale = std::pow(10.0f, 4.0f * unit(rng) - 3.5f);  // 3e-4 .. 3 of the side
          const float angle = 6.2831853f * unit(rng);
          const float stretch = std::pow(2.0f, 5.0f * unit(rng));  // up to 32: past the cap of 8
          lanes.dudx[l] = scale * std::cos(angle);
          lanes.dvdx[l] = scale * std::sin(angle);
          lanes.dudy[l] = -scale / stretch * std::sin(angle);
          lanes.dvdy[l] = scale / stretch * std::cos(angle);
          if (l == 3) lanes.dudx[l] = lanes.dvdx[l] = lanes.dudy[l] = lanes.dvdy[l] = 0.0f;
          if (l == 5) lanes.dudx[l] = INFINITY;
        }
        float out[kTextureLanes], portable[kTextureLanes];
        t.SampleGrey(lanes, out);
        t.SampleGrey(lanes, portable, TextureKernel::kPortable);
        for (int l = 0; l < kTextureLanes; ++l) {
          // The CPU's kernel (AVX2 where it has it) gives the portable bits.
          ASSERT_EQ(out[l], portable[l]) << "lane " << l;
          const float expected = t.Sample(lanes.u[l], lanes.v[l], lanes.dudx[l], lanes.dvdx[l],
                                          lanes.dudy[l], lanes.dvdy[l])
                                     .r;
          ASSERT_NEAR(out[l], expected, 2e-5f)
              << w << "x" << h << " wrap " << static_cast<int>(wrap) << " lane " << l << " u "
              << lanes.u[l] << " v " << lanes.v[l];
          ++compared;
        }
      }
      EXPECT_EQ(compared, 200 * kTextureLanes);
    }
  }
  const MipTexture rgb(2, 2, std::vector<Rgb>(4, Rgb(0.5f)), TextureWrap::kRepeat);
  float out[kTextureLanes];
  EXPECT_THROW(rgb.SampleGrey(TextureLanes{}, out), std::logic_error);
}

// The bare loop's tap (render_bench's same-work loop): one bilinear tap of
// level 0 per lane, the scalar Bilinear(0, u, v) lane by lane (to 1e-5: the
// lane kernels wrap u and v into [0, 1) before scaling, as SampleGrey does,
// so their fractions round otherwise far outside [0, 1]), its AVX2 and
// portable kernels to the bit.
TEST(Texture, BilinearGreyIsBilinearAtLevelZeroLaneByLane) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{64, 32}, std::pair{48, 40}}) {
    std::vector<float> grey(static_cast<size_t>(w) * h);
    for (float& g : grey) g = unit(rng);
    for (TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClamp}) {
      const MipTexture t(w, h, grey, wrap);
      for (int packet = 0; packet < 100; ++packet) {
        alignas(64) float u[kTextureLanes], v[kTextureLanes];
        for (int l = 0; l < kTextureLanes; ++l) {
          u[l] = 6.0f * unit(rng) - 3.0f;
          v[l] = 6.0f * unit(rng) - 3.0f;
        }
        float out[kTextureLanes], portable[kTextureLanes];
        t.BilinearGrey(u, v, out);
        t.BilinearGrey(u, v, portable, TextureKernel::kPortable);
        for (int l = 0; l < kTextureLanes; ++l) {
          ASSERT_EQ(out[l], portable[l]) << "lane " << l;
          ASSERT_NEAR(out[l], t.Bilinear(0, u[l], v[l]).r, 1e-5f)
              << w << "x" << h << " wrap " << static_cast<int>(wrap) << " u " << u[l] << " v "
              << v[l];
        }
      }
    }
  }
  const MipTexture rgb(2, 2, std::vector<Rgb>(4, Rgb(0.5f)), TextureWrap::kRepeat);
  float uv[kTextureLanes] = {}, out[kTextureLanes];
  EXPECT_THROW(rgb.BilinearGrey(uv, uv, out), std::logic_error);
}

}  // namespace
}  // namespace geoloc::renderer
