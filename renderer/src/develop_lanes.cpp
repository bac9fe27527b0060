// The grey development's lane kernels (develop_lanes.h): a portable one, the
// reference, and an AVX2 one that matches it bit for bit (integer streams,
// then the same float multiplies, adds, square roots and compares; no FMA).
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

inline std::uint32_t Rotl32(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

void DrawNormalsPortable(LaneStreams& st, int n, float* normal, std::int8_t* layer) {
  const Ziggurat& z = Ziggurat::Get();
  for (int base = 0; base < n; base += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      std::uint32_t* s0 = &st.s[0][l];
      std::uint32_t* s1 = &st.s[1][l];
      std::uint32_t* s2 = &st.s[2][l];
      std::uint32_t* s3 = &st.s[3][l];
      // xoshiro128** (Blackman and Vigna).
      const std::uint32_t bits = Rotl32(*s1 * 5u, 7) * 9u;
      const std::uint32_t t = *s1 << 9;
      *s2 ^= *s0;
      *s3 ^= *s1;
      *s1 ^= *s2;
      *s0 ^= *s3;
      *s2 ^= t;
      *s3 = Rotl32(*s3, 11);
      const int i = static_cast<int>(bits & 127u);
      const float u =
          static_cast<float>(static_cast<std::int32_t>(((bits >> 9) << 1) | 1u)) * kUniformScale -
          1.0f;
      const bool inside = std::fabs(u) < z.ratio_float[i];
      normal[base + l] = inside ? u * z.x_float[i] : u;
      layer[base + l] = static_cast<std::int8_t>(inside ? -1 : i);
    }
  }
}

__attribute__((target("avx2"))) void DrawNormalsAvx2(LaneStreams& st, int n, float* normal,
                                                     std::int8_t* layer) {
  const Ziggurat& z = Ziggurat::Get();
  __m256i s0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.s[0]));
  __m256i s1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.s[1]));
  __m256i s2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.s[2]));
  __m256i s3 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.s[3]));
  const __m256i five = _mm256_set1_epi32(5), nine = _mm256_set1_epi32(9);
  const __m256i mask7 = _mm256_set1_epi32(127), one = _mm256_set1_epi32(1);
  const __m256 scale = _mm256_set1_ps(kUniformScale), onef = _mm256_set1_ps(1.0f);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF));
  const __m256i minus_one = _mm256_set1_epi32(-1);
  for (int base = 0; base < n; base += kLanes) {
    const __m256i m5 = _mm256_mullo_epi32(s1, five);
    const __m256i bits = _mm256_mullo_epi32(
        _mm256_or_si256(_mm256_slli_epi32(m5, 7), _mm256_srli_epi32(m5, 25)), nine);
    const __m256i t = _mm256_slli_epi32(s1, 9);
    s2 = _mm256_xor_si256(s2, s0);
    s3 = _mm256_xor_si256(s3, s1);
    s1 = _mm256_xor_si256(s1, s2);
    s0 = _mm256_xor_si256(s0, s3);
    s2 = _mm256_xor_si256(s2, t);
    s3 = _mm256_or_si256(_mm256_slli_epi32(s3, 11), _mm256_srli_epi32(s3, 21));
    const __m256i i = _mm256_and_si256(bits, mask7);
    const __m256i k = _mm256_or_si256(_mm256_slli_epi32(_mm256_srli_epi32(bits, 9), 1), one);
    const __m256 u = _mm256_sub_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(k), scale), onef);
    const __m256 ratio = _mm256_i32gather_ps(z.ratio_float, i, 4);
    const __m256 x = _mm256_i32gather_ps(z.x_float, i, 4);
    const __m256 inside = _mm256_cmp_ps(_mm256_and_ps(u, abs_mask), ratio, _CMP_LT_OQ);
    _mm256_storeu_ps(normal + base, _mm256_blendv_ps(u, _mm256_mul_ps(u, x), inside));
    // Layer or -1, packed to bytes (every value fits an int8).
    const __m256i lay = _mm256_blendv_epi8(i, minus_one, _mm256_castps_si256(inside));
    const __m128i lo = _mm256_castsi256_si128(lay), hi = _mm256_extracti128_si256(lay, 1);
    const __m128i w16 = _mm_packs_epi32(lo, hi);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(layer + base), _mm_packs_epi16(w16, w16));
  }
  _mm256_store_si256(reinterpret_cast<__m256i*>(st.s[0]), s0);
  _mm256_store_si256(reinterpret_cast<__m256i*>(st.s[1]), s1);
  _mm256_store_si256(reinterpret_cast<__m256i*>(st.s[2]), s2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(st.s[3]), s3);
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

LaneStreams::LaneStreams(Random& seeder) {
  for (int l = 0; l < kLanes; l += 2) {
    for (int w = 0; w < 4; ++w) {
      const std::uint64_t bits = seeder.Next();
      s[w][l] = static_cast<std::uint32_t>(bits);
      s[w][l + 1] = static_cast<std::uint32_t>(bits >> 32);
    }
  }
  // xoshiro's one forbidden state (all zero) has probability 2^-128 per lane.
  for (int l = 0; l < kLanes; ++l) {
    if ((s[0][l] | s[1][l] | s[2][l] | s[3][l]) == 0) s[0][l] = 1;
  }
}

void DrawNormals(LaneStreams& streams, int n, float* normal, std::int8_t* layer, bool simd) {
  if (simd && CpuHasAvx2()) {
    DrawNormalsAvx2(streams, n, normal, layer);
  } else {
    DrawNormalsPortable(streams, n, normal, layer);
  }
}

bool ShotAndReadNoise(const float* mean, const float* normal, int n, float read_variance,
                      float* electrons, bool simd) {
  if (simd && CpuHasAvx2()) return ShotAndReadNoiseAvx2(mean, normal, n, read_variance, electrons);
  return ShotAndReadNoisePortable(mean, normal, n, read_variance, electrons);
}

}  // namespace geoloc::renderer::develop_lanes
