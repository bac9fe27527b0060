// The grey development's lane kernels (develop_lanes.h): a portable one, the
// reference, and an AVX2 one that matches it bit for bit (the same integer
// hash, then the same float multiplies, adds, square roots and compares; no
// FMA).
#include "develop_lanes.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "cpu_features.h"

namespace geoloc::renderer::develop_lanes {
namespace {

using Ziggurat = Random::Ziggurat;

// u in (-1, 1) from the top 23 bits: (2k + 1) 2^-23 - 1, every step exact in float.
constexpr float kUniformScale = 0x1p-23f;

// The ziggurat's rectangle test of one 32-bit draw (bits: layer from the low
// 7, u from the top 23), as Random::Gaussian does with 64 bits.
inline void RectangleTest(const Ziggurat& z, std::uint32_t bits, float* normal,
                          std::int8_t* layer) {
  const int i = static_cast<int>(bits & 127u);
  const float u =
      static_cast<float>(static_cast<std::int32_t>(((bits >> 9) << 1) | 1u)) * kUniformScale - 1.0f;
  const bool inside = std::fabs(u) < z.ratio_float[i];
  *normal = inside ? u * z.x_float[i] : u;
  *layer = static_cast<std::int8_t>(inside ? -1 : i);
}

void DrawNormalsPortable(std::uint64_t row_key, int x_first, int n, float* normal,
                         std::int8_t* layer) {
  const Ziggurat& z = Ziggurat::Get();
  for (int i = 0; i < n; ++i) {
    const std::uint32_t bits = PixelBits(row_key, static_cast<std::uint32_t>(x_first + i));
    RectangleTest(z, bits, &normal[i], &layer[i]);
  }
}

__attribute__((target("avx2"))) inline __m256i Mix32Avx2(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(0x7feb352d));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x846ca68bu)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

__attribute__((target("avx2"))) void DrawNormalsAvx2(std::uint64_t row_key, int x_first, int n,
                                                     float* normal, std::int8_t* layer) {
  const Ziggurat& z = Ziggurat::Get();
  const __m256i key_lo = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(row_key)));
  const __m256i key_hi =
      _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(row_key >> 32)));
  const __m256i step = _mm256_set1_epi32(kLanes);
  __m256i x =
      _mm256_add_epi32(_mm256_set1_epi32(x_first), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  const __m256i mask7 = _mm256_set1_epi32(127), one = _mm256_set1_epi32(1);
  const __m256 scale = _mm256_set1_ps(kUniformScale), onef = _mm256_set1_ps(1.0f);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF));
  const __m256i minus_one = _mm256_set1_epi32(-1);
  for (int base = 0; base < n; base += kLanes) {
    const __m256i bits =
        Mix32Avx2(_mm256_add_epi32(Mix32Avx2(_mm256_xor_si256(x, key_lo)), key_hi));
    x = _mm256_add_epi32(x, step);
    const __m256i i = _mm256_and_si256(bits, mask7);
    const __m256i k = _mm256_or_si256(_mm256_slli_epi32(_mm256_srli_epi32(bits, 9), 1), one);
    const __m256 u = _mm256_sub_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(k), scale), onef);
    const __m256 ratio = _mm256_i32gather_ps(z.ratio_float, i, 4);
    const __m256 xs = _mm256_i32gather_ps(z.x_float, i, 4);
    const __m256 inside = _mm256_cmp_ps(_mm256_and_ps(u, abs_mask), ratio, _CMP_LT_OQ);
    _mm256_storeu_ps(normal + base, _mm256_blendv_ps(u, _mm256_mul_ps(u, xs), inside));
    // Layer or -1, packed to bytes (every value fits an int8).
    const __m256i lay = _mm256_blendv_epi8(i, minus_one, _mm256_castps_si256(inside));
    const __m128i lo = _mm256_castsi256_si128(lay), hi = _mm256_extracti128_si256(lay, 1);
    const __m128i w16 = _mm_packs_epi32(lo, hi);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(layer + base), _mm_packs_epi16(w16, w16));
  }
}

bool ShotAndReadNoisePortable(const float* mean, const float* normal, int n, float read_variance,
                              float* electrons) {
  bool any_dark = false;
  for (int x = 0; x < n; ++x) {
    const float m = mean[x];
    const bool bright = m >= kNormalFromElectrons;
    electrons[x] = bright ? std::max(0.0f, m + std::sqrt(m + read_variance) * normal[x]) : -1.0f;
    any_dark |= !bright;
  }
  return any_dark;
}

__attribute__((target("avx2"))) bool ShotAndReadNoiseAvx2(const float* mean, const float* normal,
                                                          int n, float read_variance,
                                                          float* electrons) {
  const __m256 rv = _mm256_set1_ps(read_variance), zero = _mm256_setzero_ps();
  const __m256 threshold = _mm256_set1_ps(kNormalFromElectrons), dark = _mm256_set1_ps(-1.0f);
  int dark_lanes = 0;
  for (int x = 0; x < n; x += kLanes) {
    const __m256 m = _mm256_loadu_ps(mean + x);
    const __m256 g = _mm256_loadu_ps(normal + x);
    const __m256 e = _mm256_max_ps(
        _mm256_add_ps(m, _mm256_mul_ps(_mm256_sqrt_ps(_mm256_add_ps(m, rv)), g)), zero);
    const __m256 bright = _mm256_cmp_ps(m, threshold, _CMP_GE_OQ);
    _mm256_storeu_ps(electrons + x, _mm256_blendv_ps(dark, e, bright));
    dark_lanes |= ~_mm256_movemask_ps(bright) & 0xFF;
  }
  return dark_lanes != 0;
}

}  // namespace

void DrawNormals(std::uint64_t row_key, int x_first, int n, float* normal, std::int8_t* layer,
                 bool simd) {
  if (simd && CpuHasAvx2()) {
    DrawNormalsAvx2(row_key, x_first, n, normal, layer);
  } else {
    DrawNormalsPortable(row_key, x_first, n, normal, layer);
  }
}

bool ShotAndReadNoise(const float* mean, const float* normal, int n, float read_variance,
                      float* electrons, bool simd) {
  if (simd && CpuHasAvx2()) return ShotAndReadNoiseAvx2(mean, normal, n, read_variance, electrons);
  return ShotAndReadNoisePortable(mean, normal, n, read_variance, electrons);
}

}  // namespace geoloc::renderer::develop_lanes
