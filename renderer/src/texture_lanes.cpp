// MipTexture::SampleGrey: the footprint filter of MipTexture::Sample for a
// packet of kTextureLanes samples, lane-parallel: selects and masked weights
// instead of lane-dependent branches. Two kernels: a portable one (loops over
// the lanes) and an AVX2 one (8 lanes a register, texel reads as gathers),
// chosen at run time. Both perform the same IEEE operations in the same
// order with no FMA contraction, so they give the same bits on every CPU.
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cpu_features.h"
#include "geoloc/renderer/texture.h"
#include "texture_filter.h"

namespace geoloc::renderer {
namespace {

using texture_filter::FastLog2;
using texture_filter::kLodBias;
using texture_filter::kMaxAnisotropy;
using texture_filter::kTapSlack;

constexpr int kLanes = kTextureLanes;

constexpr float kMaxFloat = 3.4028235e38f;
constexpr float kCoordLimit = 1e6f;  // |u|, |v| beyond this are clamped (the wrap needs ints)

// The portable kernel uses std::floor, std::ceil, std::min, std::max and
// std::clamp; for the finite values it sees they equal the AVX2 kernel's
// round, min and max instructions.

using LevelTable = detail::TextureLevelTable;

// One bilinear tap per lane at that lane's level, `weight` times, added to
// `acc`. Texel centres at (i + 0.5) / width, as in MipTexture::BilinearInto.
template <bool repeat>
[[gnu::always_inline]] inline void BilinearLanes(const LevelTable& t, const float* texels,
                                                 const int* level, const float* u, const float* v,
                                                 const float* weight, float* acc) {
  for (int l = 0; l < kLanes; ++l) {
    const int k = level[l];
    const float fw = t.fwidth[k];
    const float fh = t.fheight[k];
    const int w = t.width[k];
    const int h = t.height[k];
    // Repeat: wrap the coordinate into [0, 1) first (texel -1 is texel w-1).
    const float uc = std::clamp(u[l], -kCoordLimit, kCoordLimit);
    const float vc = std::clamp(v[l], -kCoordLimit, kCoordLimit);
    const float uu = repeat ? uc - std::floor(uc) : uc;
    const float vv = repeat ? vc - std::floor(vc) : vc;
    // Clamped to a range whose integer conversion is defined; outside it a
    // clamped texture reads its edge texel either way.
    const float x = std::clamp(uu * fw - 0.5f, -2.0f, fw + 1.0f);
    const float y = std::clamp(vv * fh - 0.5f, -2.0f, fh + 1.0f);
    const float xf = std::floor(x);
    const float yf = std::floor(y);
    const float ax = x - xf;
    const float ay = y - yf;
    const int ix = static_cast<int>(xf);
    const int iy = static_cast<int>(yf);
    // Repeat: texel -1 is texel w - 1 and texel w is texel 0. Clamp: the edge.
    const int x0 = repeat ? (ix < 0 ? w - 1 : ix) : std::clamp(ix, 0, w - 1);
    const int x1 = repeat ? (ix + 1 >= w ? 0 : ix + 1) : std::clamp(ix + 1, 0, w - 1);
    const int y0 = repeat ? (iy < 0 ? h - 1 : iy) : std::clamp(iy, 0, h - 1);
    const int y1 = repeat ? (iy + 1 >= h ? 0 : iy + 1) : std::clamp(iy + 1, 0, h - 1);
    const int row0 = t.offset[k] + y0 * w;
    const int row1 = t.offset[k] + y1 * w;
    const float w00 = (1.0f - ax) * (1.0f - ay) * weight[l];
    const float w10 = ax * (1.0f - ay) * weight[l];
    const float w01 = (1.0f - ax) * ay * weight[l];
    const float w11 = ax * ay * weight[l];
    acc[l] += w00 * texels[row0 + x0] + w10 * texels[row0 + x1] + w01 * texels[row1 + x0] +
              w11 * texels[row1 + x1];
  }
}

// The portable kernel: the reference the AVX2 kernel matches bit for bit.
void SampleGreyPortable(const LevelTable& t, const float* texels, bool repeat,
                        const TextureLanes& in, float* out) {
  alignas(64) float mu[kLanes], mv[kLanes], inv[kLanes], w_fine[kLanes], w_coarse[kLanes];
  alignas(64) int taps[kLanes], fine[kLanes], coarse[kLanes];
  const float w0 = t.fwidth[0];
  const float h0 = t.fheight[0];
  const int last = t.count - 1;
  for (int l = 0; l < kLanes; ++l) {
    // Footprint axes in level-0 texels; the longer one is the major axis.
    const float ax = in.dudx[l] * w0, ay = in.dvdx[l] * h0;
    const float bx = in.dudy[l] * w0, by = in.dvdy[l] * h0;
    const float la2 = ax * ax + ay * ay;
    const float lb2 = bx * bx + by * by;
    const bool swap = lb2 > la2;
    const float major2 = swap ? lb2 : la2;
    const float minor2 = swap ? la2 : lb2;
    // No usable footprint (zero, inf or NaN): one bilinear tap at level 0.
    const bool ok = (major2 > 0.0f) & (major2 <= kMaxFloat) & (minor2 >= 0.0f);
    const float major = std::sqrt(ok ? major2 : 1.0f);
    const float minor = std::sqrt(ok ? minor2 : 1.0f);
    mu[l] = ok ? (swap ? in.dudy[l] : in.dudx[l]) : 0.0f;
    mv[l] = ok ? (swap ? in.dvdy[l] : in.dvdx[l]) : 0.0f;
    // minor > 0 wherever minor * kMaxAnisotropy >= major > 0.
    const float ratio = major / std::max(minor, 1e-30f);
    const int by_ratio = std::clamp(static_cast<int>(std::ceil(std::min(ratio, 9.0f) - kTapSlack)),
                                    1, kMaxAnisotropy);
    const int n = !ok ? 1 : (minor * kMaxAnisotropy < major ? kMaxAnisotropy : by_ratio);
    taps[l] = n;
    const float inv_n = 1.0f / static_cast<float>(n);
    inv[l] = inv_n;
    const float width_texels = std::max(major * inv_n, minor);
    const float lod = (ok & (width_texels > 1.0f)) ? FastLog2(width_texels) + kLodBias : 0.0f;
    // Trilinear: the two levels around lod (one at either end of the chain).
    const bool top = lod >= static_cast<float>(last);
    const bool inside = !top & (lod > 0.0f);
    const int f = top ? last : (inside ? static_cast<int>(lod) : 0);
    fine[l] = f;
    coarse[l] = inside ? f + 1 : f;
    const float a = inside ? lod - static_cast<float>(f) : 0.0f;
    w_fine[l] = (1.0f - a) * inv_n;
    w_coarse[l] = a * inv_n;
  }
  int max_taps = 1;
  for (int l = 0; l < kLanes; ++l) max_taps = std::max(max_taps, taps[l]);
  alignas(64) float acc[kLanes] = {};
  alignas(64) float tu[kLanes], tv[kLanes], wf[kLanes], wc[kLanes];
  for (int i = 0; i < max_taps; ++i) {
    for (int l = 0; l < kLanes; ++l) {
      const bool active = i < taps[l];
      const float s = taps[l] == 1 ? 0.0f : (static_cast<float>(i) + 0.5f) * inv[l] - 0.5f;
      tu[l] = in.u[l] + s * mu[l];
      tv[l] = in.v[l] + s * mv[l];
      wf[l] = active ? w_fine[l] : 0.0f;
      wc[l] = active ? w_coarse[l] : 0.0f;
    }
    if (repeat) {
      BilinearLanes<true>(t, texels, fine, tu, tv, wf, acc);
      BilinearLanes<true>(t, texels, coarse, tu, tv, wc, acc);
    } else {
      BilinearLanes<false>(t, texels, fine, tu, tv, wf, acc);
      BilinearLanes<false>(t, texels, coarse, tu, tv, wc, acc);
    }
  }
  for (int l = 0; l < kLanes; ++l) out[l] = acc[l];
}

// Each lane's level: its sizes and where its texels start.
struct Level8 {
  __m256 fw, fh;
  __m256i w, h, off;  // off: the level's first float in the padded rows
};

// The sizes need no table: the chain halves exactly (BuildChain), so level
// k is width >> k by height >> k, and their floats are those ints converted,
// as fwidth and fheight are. The offsets are two in-register permutes of
// 8 levels each: a chain has at most 16 levels, since a 17th needs both
// sides divisible by 2^16, 2^32 texels, beyond what a one-channel texture
// may hold (BuildChain checks both).
__attribute__((target("avx2"))) inline Level8 LevelLanes8(const LevelTable& t, __m256i level) {
  const __m256i w = _mm256_srlv_epi32(_mm256_set1_epi32(t.width[0]), level);
  const __m256i h = _mm256_srlv_epi32(_mm256_set1_epi32(t.height[0]), level);
  const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.pair_offset));
  const __m256i hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.pair_offset + 8));
  const __m256i off = _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(lo, level),
                                         _mm256_permutevar8x32_epi32(hi, level),
                                         _mm256_cmpgt_epi32(level, _mm256_set1_epi32(7)));
  return {_mm256_cvtepi32_ps(w), _mm256_cvtepi32_ps(h), w, h, off};
}

// Two texels of a row for each of 8 lanes: the floats at pairs + index and
// pairs + index + 1, as two 4-lane 64-bit gathers (half the elements of four
// 32-bit gathers), split into the left and the right texels.
__attribute__((target("avx2"))) inline void GatherPairs8(const float* pairs, __m256i index,
                                                         __m256* left, __m256* right) {
  const auto* base = reinterpret_cast<const long long*>(pairs);
  const __m256 a = _mm256_castsi256_ps(
      _mm256_i32gather_epi64(base, _mm256_castsi256_si128(index), 4));  // lanes 0-3
  const __m256 b = _mm256_castsi256_ps(
      _mm256_i32gather_epi64(base, _mm256_extracti128_si256(index, 1), 4));  // lanes 4-7
  // Per 128-bit half: evens (left texels) and odds (right texels) of a and b
  // give lanes 0 1 4 5 | 2 3 6 7; the 64-bit permute puts them in order.
  const __m256 even = _mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 odd = _mm256_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1));
  *left = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(even), _MM_SHUFFLE(3, 1, 2, 0)));
  *right = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(odd), _MM_SHUFFLE(3, 1, 2, 0)));
}

// One bilinear tap per lane, BilinearLanes step for step, its texels read
// from the padded rows (MipTexture::lane_pairs_): the wrap or clamp of
// column ix and ix + 1 is the padded pair at ix + 1, ix clamped to
// [-1, width - 1], so the texel values, and with them the sum, are the same.
__attribute__((target("avx2"))) inline __m256 Bilinear8(const Level8& level, const float* pairs,
                                                        bool repeat, __m256 u, __m256 v,
                                                        __m256 weight, __m256 acc) {
  const __m256 fw = level.fw;
  const __m256 fh = level.fh;
  const __m256i w = level.w;
  const __m256i h = level.h;
  const __m256i off = level.off;
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 limit = _mm256_set1_ps(kCoordLimit);
  __m256 uu = _mm256_min_ps(_mm256_max_ps(u, _mm256_sub_ps(_mm256_setzero_ps(), limit)), limit);
  __m256 vv = _mm256_min_ps(_mm256_max_ps(v, _mm256_sub_ps(_mm256_setzero_ps(), limit)), limit);
  if (repeat) {
    uu = _mm256_sub_ps(uu, _mm256_floor_ps(uu));
    vv = _mm256_sub_ps(vv, _mm256_floor_ps(vv));
  }
  const __m256 x = _mm256_min_ps(
      _mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(uu, fw), half), _mm256_set1_ps(-2.0f)),
      _mm256_add_ps(fw, one));
  const __m256 y = _mm256_min_ps(
      _mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(vv, fh), half), _mm256_set1_ps(-2.0f)),
      _mm256_add_ps(fh, one));
  const __m256 xf = _mm256_floor_ps(x);
  const __m256 yf = _mm256_floor_ps(y);
  const __m256 ax = _mm256_sub_ps(x, xf);
  const __m256 ay = _mm256_sub_ps(y, yf);
  const __m256i ix = _mm256_cvttps_epi32(xf);
  const __m256i iy = _mm256_cvttps_epi32(yf);
  const __m256i ione = _mm256_set1_epi32(1);
  const __m256i zero = _mm256_setzero_si256();
  const __m256i iy1 = _mm256_add_epi32(iy, ione);
  const __m256i wm1 = _mm256_sub_epi32(w, ione);
  const __m256i hm1 = _mm256_sub_epi32(h, ione);
  // Padded column of the pair: ix + 1, ix in [-1, w - 1] (repeat keeps it
  // there already; clamp's -2 and w, w + 1 read the same edge texel twice).
  const __m256i column =
      _mm256_add_epi32(_mm256_min_epi32(_mm256_max_epi32(ix, _mm256_set1_epi32(-1)), wm1), ione);
  __m256i y0, y1;
  if (repeat) {  // row -1 is row h - 1, row h is row 0
    y0 = _mm256_blendv_epi8(iy, hm1, _mm256_cmpgt_epi32(zero, iy));
    y1 = _mm256_blendv_epi8(iy1, zero, _mm256_cmpgt_epi32(iy1, hm1));
  } else {
    y0 = _mm256_min_epi32(_mm256_max_epi32(iy, zero), hm1);
    y1 = _mm256_min_epi32(_mm256_max_epi32(iy1, zero), hm1);
  }
  const __m256i stride = _mm256_add_epi32(w, _mm256_set1_epi32(2));
  const __m256i row0 = _mm256_add_epi32(off, _mm256_mullo_epi32(y0, stride));
  const __m256i row1 = _mm256_add_epi32(off, _mm256_mullo_epi32(y1, stride));
  __m256 t00, t10, t01, t11;
  GatherPairs8(pairs, _mm256_add_epi32(row0, column), &t00, &t10);
  GatherPairs8(pairs, _mm256_add_epi32(row1, column), &t01, &t11);
  const __m256 bx = _mm256_sub_ps(one, ax);
  const __m256 by = _mm256_sub_ps(one, ay);
  const __m256 w00 = _mm256_mul_ps(_mm256_mul_ps(bx, by), weight);
  const __m256 w10 = _mm256_mul_ps(_mm256_mul_ps(ax, by), weight);
  const __m256 w01 = _mm256_mul_ps(_mm256_mul_ps(bx, ay), weight);
  const __m256 w11 = _mm256_mul_ps(_mm256_mul_ps(ax, ay), weight);
  __m256 sum = _mm256_add_ps(_mm256_mul_ps(w00, t00), _mm256_mul_ps(w10, t10));
  sum = _mm256_add_ps(sum, _mm256_mul_ps(w01, t01));
  sum = _mm256_add_ps(sum, _mm256_mul_ps(w11, t11));
  return _mm256_add_ps(acc, sum);
}

__attribute__((target("avx2"))) void SampleGrey8Avx2(const LevelTable& t, const float* pairs,
                                                     bool repeat, const TextureLanes& in, int base,
                                                     float* out) {
  const __m256 dudx = _mm256_loadu_ps(in.dudx + base);
  const __m256 dvdx = _mm256_loadu_ps(in.dvdx + base);
  const __m256 dudy = _mm256_loadu_ps(in.dudy + base);
  const __m256 dvdy = _mm256_loadu_ps(in.dvdy + base);
  const __m256 u = _mm256_loadu_ps(in.u + base);
  const __m256 v = _mm256_loadu_ps(in.v + base);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 w0 = _mm256_set1_ps(t.fwidth[0]);
  const __m256 h0 = _mm256_set1_ps(t.fheight[0]);
  const __m256 ax = _mm256_mul_ps(dudx, w0), ay = _mm256_mul_ps(dvdx, h0);
  const __m256 bx = _mm256_mul_ps(dudy, w0), by = _mm256_mul_ps(dvdy, h0);
  const __m256 la2 = _mm256_add_ps(_mm256_mul_ps(ax, ax), _mm256_mul_ps(ay, ay));
  const __m256 lb2 = _mm256_add_ps(_mm256_mul_ps(bx, bx), _mm256_mul_ps(by, by));
  const __m256 swap = _mm256_cmp_ps(lb2, la2, _CMP_GT_OQ);
  const __m256 major2 = _mm256_blendv_ps(la2, lb2, swap);
  const __m256 minor2 = _mm256_blendv_ps(lb2, la2, swap);
  const __m256 ok =
      _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(major2, zero, _CMP_GT_OQ),
                                  _mm256_cmp_ps(major2, _mm256_set1_ps(kMaxFloat), _CMP_LE_OQ)),
                    _mm256_cmp_ps(minor2, zero, _CMP_GE_OQ));
  const __m256 major = _mm256_sqrt_ps(_mm256_blendv_ps(one, major2, ok));
  const __m256 minor = _mm256_sqrt_ps(_mm256_blendv_ps(one, minor2, ok));
  const __m256 mu = _mm256_and_ps(ok, _mm256_blendv_ps(dudx, dudy, swap));
  const __m256 mv = _mm256_and_ps(ok, _mm256_blendv_ps(dvdx, dvdy, swap));
  const __m256 ratio = _mm256_div_ps(major, _mm256_max_ps(minor, _mm256_set1_ps(1e-30f)));
  const __m256i ione = _mm256_set1_epi32(1);
  const __m256i imax = _mm256_set1_epi32(kMaxAnisotropy);
  const __m256i by_ratio = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_cvttps_epi32(_mm256_ceil_ps(_mm256_sub_ps(
                           _mm256_min_ps(ratio, _mm256_set1_ps(9.0f)), _mm256_set1_ps(kTapSlack)))),
                       ione),
      imax);
  const __m256 capped = _mm256_cmp_ps(
      _mm256_mul_ps(minor, _mm256_set1_ps(static_cast<float>(kMaxAnisotropy))), major, _CMP_LT_OQ);
  __m256i n = _mm256_blendv_epi8(by_ratio, imax, _mm256_castps_si256(capped));
  n = _mm256_blendv_epi8(ione, n, _mm256_castps_si256(ok));
  const __m256 nf = _mm256_cvtepi32_ps(n);
  const __m256 inv = _mm256_div_ps(one, nf);
  const __m256 width_texels = _mm256_max_ps(_mm256_mul_ps(major, inv), minor);
  // FastLog2, lane-parallel.
  const __m256i bits = _mm256_castps_si256(width_texels);
  const __m256 exponent = _mm256_cvtepi32_ps(
      _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(255)),
                       _mm256_set1_epi32(127)));
  const __m256 m = _mm256_castsi256_ps(_mm256_or_si256(
      _mm256_and_si256(bits, _mm256_set1_epi32(0x007FFFFF)), _mm256_set1_epi32(0x3F800000)));
  __m256 poly =
      _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(-0.34484843f), m), _mm256_set1_ps(2.02466578f));
  poly = _mm256_mul_ps(poly, m);
  const __m256 log2w = _mm256_sub_ps(_mm256_add_ps(exponent, poly), _mm256_set1_ps(0.67487759f));
  const __m256 use_lod = _mm256_and_ps(ok, _mm256_cmp_ps(width_texels, one, _CMP_GT_OQ));
  const __m256 lod = _mm256_and_ps(use_lod, _mm256_add_ps(log2w, _mm256_set1_ps(kLodBias)));
  const __m256 lastf = _mm256_set1_ps(static_cast<float>(t.count - 1));
  const __m256 top = _mm256_cmp_ps(lod, lastf, _CMP_GE_OQ);
  const __m256 inside = _mm256_andnot_ps(top, _mm256_cmp_ps(lod, zero, _CMP_GT_OQ));
  const __m256i lodi = _mm256_and_si256(_mm256_castps_si256(inside), _mm256_cvttps_epi32(lod));
  const __m256i fine =
      _mm256_blendv_epi8(lodi, _mm256_set1_epi32(t.count - 1), _mm256_castps_si256(top));
  const __m256i coarse =
      _mm256_add_epi32(fine, _mm256_and_si256(_mm256_castps_si256(inside), ione));
  const __m256 a = _mm256_and_ps(inside, _mm256_sub_ps(lod, _mm256_cvtepi32_ps(fine)));
  const __m256 w_fine = _mm256_mul_ps(_mm256_sub_ps(one, a), inv);
  const __m256 w_coarse = _mm256_mul_ps(a, inv);
  alignas(32) int taps[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(taps), n);
  int max_taps = 1;
  for (int l = 0; l < 8; ++l) max_taps = std::max(max_taps, taps[l]);
  const __m256 single = _mm256_castsi256_ps(_mm256_cmpeq_epi32(n, ione));
  const Level8 fine_level = LevelLanes8(t, fine);
  const Level8 coarse_level = LevelLanes8(t, coarse);
  const bool any_coarse =
      _mm256_movemask_ps(_mm256_cmp_ps(w_coarse, _mm256_setzero_ps(), _CMP_NEQ_UQ)) != 0;
  __m256 acc = _mm256_setzero_ps();
  for (int i = 0; i < max_taps; ++i) {
    const __m256 active = _mm256_castsi256_ps(_mm256_cmpgt_epi32(n, _mm256_set1_epi32(i)));
    const __m256 s = _mm256_andnot_ps(
        single, _mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(static_cast<float>(i) + 0.5f), inv),
                              _mm256_set1_ps(0.5f)));
    const __m256 tu = _mm256_add_ps(u, _mm256_mul_ps(s, mu));
    const __m256 tv = _mm256_add_ps(v, _mm256_mul_ps(s, mv));
    acc = Bilinear8(fine_level, pairs, repeat, tu, tv, _mm256_and_ps(active, w_fine), acc);
    // Magnified lanes (lod <= 0: at 4 spp most of the ground) have no
    // coarse level; adding its zero-weight tap would not change the sum.
    if (any_coarse) {
      acc = Bilinear8(coarse_level, pairs, repeat, tu, tv, _mm256_and_ps(active, w_coarse), acc);
    }
  }
  _mm256_storeu_ps(out + base, acc);
}

// One bilinear tap at level 0 for 8 lanes (BilinearGrey).
__attribute__((target("avx2"))) void BilinearGrey8Avx2(const LevelTable& t, const float* pairs,
                                                       bool repeat, const float* u, const float* v,
                                                       float* out) {
  const Level8 level = LevelLanes8(t, _mm256_setzero_si256());
  _mm256_storeu_ps(out, Bilinear8(level, pairs, repeat, _mm256_loadu_ps(u), _mm256_loadu_ps(v),
                                  _mm256_set1_ps(1.0f), _mm256_setzero_ps()));
}

}  // namespace

void MipTexture::SampleGrey(const TextureLanes& lanes, float* out, TextureKernel kernel) const {
  if (channels_ != 1) throw std::logic_error("MipTexture::SampleGrey: the texture has 3 channels");
  const LevelTable& table = lane_levels_;
  const bool repeat = wrap_ == TextureWrap::kRepeat;
  if (kernel == TextureKernel::kAuto && CpuHasAvx2()) {
    SampleGrey8Avx2(table, lane_pairs_.data(), repeat, lanes, 0, out);
    SampleGrey8Avx2(table, lane_pairs_.data(), repeat, lanes, 8, out);
    return;
  }
  SampleGreyPortable(table, texels_.data(), repeat, lanes, out);
}

void MipTexture::BilinearGrey(const float* u, const float* v, float* out,
                              TextureKernel kernel) const {
  if (channels_ != 1) {
    throw std::logic_error("MipTexture::BilinearGrey: the texture has 3 channels");
  }
  const LevelTable& table = lane_levels_;
  const bool repeat = wrap_ == TextureWrap::kRepeat;
  if (kernel == TextureKernel::kAuto && CpuHasAvx2()) {
    BilinearGrey8Avx2(table, lane_pairs_.data(), repeat, u, v, out);
    BilinearGrey8Avx2(table, lane_pairs_.data(), repeat, u + 8, v + 8, out + 8);
    return;
  }
  alignas(64) int level[kLanes] = {};
  alignas(64) float weight[kLanes], acc[kLanes] = {};
  for (int l = 0; l < kLanes; ++l) weight[l] = 1.0f;
  if (repeat) {
    BilinearLanes<true>(table, texels_.data(), level, u, v, weight, acc);
  } else {
    BilinearLanes<false>(table, texels_.data(), level, u, v, weight, acc);
  }
  for (int l = 0; l < kLanes; ++l) out[l] = acc[l];
}

}  // namespace geoloc::renderer
