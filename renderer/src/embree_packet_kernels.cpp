#include "embree_packet_kernels.h"

#include <immintrin.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cstring>

#include "cpu_features.h"

namespace geoloc::renderer {

ScopedFlushToZero::ScopedFlushToZero() : saved_csr_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

ScopedFlushToZero::~ScopedFlushToZero() { _mm_setcsr(saved_csr_); }

namespace {

// The primary rays of pixels x0 .. x0 + count - 1 of a camera row, into the
// Embree packet: shared by the renderer and the bare loop, so that both
// trace the same rays. Lanes past `count` repeat pixel x0 and are invalid.
// The portable kernel; FillPrimaryRays8Avx2 gives its bits.
template <bool kDifferentials>
void FillPrimaryRaysPortable(const NavFromCameraF& pose, const CameraRay* row, int x0, int count,
                             RTCRayHit16& rh, int* valid, PacketRays& rays) {
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    const CameraRay& ray = row[on ? x0 + i : x0];
    float d[3];
    pose.Rotate(ray.x, ray.y, 1.0f, d);
    for (int c = 0; c < 3; ++c) rays.dir[c][i] = d[c];
    if (kDifferentials) {
      float dx[3], dy[3];
      pose.Rotate(ray.dx_du, ray.dy_du, 0.0f, dx);
      pose.Rotate(ray.dx_dv, ray.dy_dv, 0.0f, dy);
      for (int c = 0; c < 3; ++c) {
        rays.ddx[c][i] = dx[c];
        rays.ddy[c][i] = dy[c];
      }
    }
    rh.ray.org_x[i] = pose.p_in_nav[0];
    rh.ray.org_y[i] = pose.p_in_nav[1];
    rh.ray.org_z[i] = pose.p_in_nav[2];
    rh.ray.dir_x[i] = d[0];
    rh.ray.dir_y[i] = d[1];
    rh.ray.dir_z[i] = d[2];
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = INFINITY;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

// R (x, y, z) for 8 lanes, row by row in NavFromCameraF::Rotate's order.
__attribute__((target("avx2"))) inline void Rotate8(const NavFromCameraF& pose, __m256 x, __m256 y,
                                                    bool unit_z, float* out0, float* out1,
                                                    float* out2) {
  float* out[3] = {out0, out1, out2};
  for (int i = 0; i < 3; ++i) {
    __m256 r = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(pose.R_nav_from_camera[i][0]), x),
                             _mm256_mul_ps(_mm256_set1_ps(pose.R_nav_from_camera[i][1]), y));
    // r[i][2] * z: z = 1 (a direction) or 0 (a differential), as the portable kernel multiplies.
    r = _mm256_add_ps(r, _mm256_set1_ps(pose.R_nav_from_camera[i][2] * (unit_z ? 1.0f : 0.0f)));
    _mm256_store_ps(out[i], r);
  }
}

// Rows a, b, c, d (each two 4-float halves) to columns, half by half.
__attribute__((target("avx2"))) inline void Transpose4x4(const __m256* in, __m256* out) {
  const __m256 t0 = _mm256_unpacklo_ps(in[0], in[1]);  // a0 b0 a1 b1
  const __m256 t1 = _mm256_unpackhi_ps(in[0], in[1]);  // a2 b2 a3 b3
  const __m256 t2 = _mm256_unpacklo_ps(in[2], in[3]);  // c0 d0 c1 d1
  const __m256 t3 = _mm256_unpackhi_ps(in[2], in[3]);  // c2 d2 c3 d3
  out[0] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  out[1] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  out[2] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  out[3] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
}

template <bool kDifferentials>
__attribute__((target("avx2"))) void FillPrimaryRays8Avx2(const NavFromCameraF& pose,
                                                          const CameraRay* row, int x0, int count,
                                                          int base, RTCRayHit16& rh, int* valid,
                                                          PacketRays& rays) {
  static_assert(sizeof(CameraRay) == 6 * sizeof(float), "CameraRay is six floats");
  const __m256i lane =
      _mm256_add_epi32(_mm256_set1_epi32(base), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  const __m256i on = _mm256_cmpgt_epi32(_mm256_set1_epi32(count), lane);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(valid + base), on);
  // The six fields of each lane's CameraRay, one register per field.
  __m256 field[6];
  if (count >= base + 8) {
    // All 8 lanes used: 4 x 4 transposes of 128-bit loads (rays base+i and
    // base+4+i share a row), fields 0-3 from the first, 2-5 from the second.
    const CameraRay* r = row + x0 + base;
    __m256 lo[4], hi[4];
    for (int i = 0; i < 4; ++i) {
      lo[i] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(&r[i].x)),
                                   _mm_loadu_ps(&r[i + 4].x), 1);
      hi[i] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(&r[i].dx_du)),
                                   _mm_loadu_ps(&r[i + 4].dx_du), 1);
    }
    __m256 t[4];
    Transpose4x4(lo, t);
    field[0] = t[0];
    field[1] = t[1];
    Transpose4x4(hi, t);
    field[2] = t[0];
    field[3] = t[1];
    field[4] = t[2];
    field[5] = t[3];
  } else {
    // Float offsets of each lane's CameraRay from pixel x0 (0 for unused lanes).
    const __m256i index = _mm256_and_si256(on, _mm256_mullo_epi32(lane, _mm256_set1_epi32(6)));
    const float* first = &row[x0].x;
    for (int k = 0; k < 6; ++k) field[k] = _mm256_i32gather_ps(first + k, index, 4);
  }
  Rotate8(pose, field[0], field[1], true, rays.dir[0] + base, rays.dir[1] + base,
          rays.dir[2] + base);
  if (kDifferentials) {
    Rotate8(pose, field[2], field[3], false, rays.ddx[0] + base, rays.ddx[1] + base,
            rays.ddx[2] + base);
    Rotate8(pose, field[4], field[5], false, rays.ddy[0] + base, rays.ddy[1] + base,
            rays.ddy[2] + base);
  }
  _mm256_storeu_ps(rh.ray.org_x + base, _mm256_set1_ps(pose.p_in_nav[0]));
  _mm256_storeu_ps(rh.ray.org_y + base, _mm256_set1_ps(pose.p_in_nav[1]));
  _mm256_storeu_ps(rh.ray.org_z + base, _mm256_set1_ps(pose.p_in_nav[2]));
  _mm256_storeu_ps(rh.ray.dir_x + base, _mm256_load_ps(rays.dir[0] + base));
  _mm256_storeu_ps(rh.ray.dir_y + base, _mm256_load_ps(rays.dir[1] + base));
  _mm256_storeu_ps(rh.ray.dir_z + base, _mm256_load_ps(rays.dir[2] + base));
  _mm256_storeu_ps(rh.ray.tnear + base, _mm256_setzero_ps());
  _mm256_storeu_ps(rh.ray.tfar + base, _mm256_set1_ps(INFINITY));
  _mm256_storeu_ps(rh.ray.time + base, _mm256_setzero_ps());
  const __m256i ones = _mm256_set1_epi32(-1);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rh.ray.mask + base), ones);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rh.ray.id + base), lane);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rh.ray.flags + base), _mm256_setzero_si256());
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rh.hit.geomID + base), ones);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rh.hit.instID[0] + base), ones);
}

// Ray differentials (Igehy): dP = t dD - (t dD.n / D.n) D, on the plane of
// the hit. The lane-by-lane part of PacketHits (normals, points,
// footprints); PacketHits8Avx2 gives its bits.
void PacketHitsPortable(const NavFromCameraF& pose, const RTCRayHit16& rh, const PacketRays& rays,
                        int count, HitLanes& hits, ShadingLanes& shading) {
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) & (i < count);
    const float t = on ? rh.ray.tfar[i] : 0.0f;
    const float d0 = rays.dir[0][i], d1 = rays.dir[1][i], d2 = rays.dir[2][i];
    const float gx = rh.hit.Ng_x[i], gy = rh.hit.Ng_y[i], gz = rh.hit.Ng_z[i];
    const float len2 = gx * gx + gy * gy + gz * gz;
    const float inv_len = 1.0f / std::sqrt((on & (len2 > 0.0f)) ? len2 : 1.0f);
    const float dn_raw = (d0 * gx + d1 * gy + d2 * gz) * inv_len;
    const float sign = dn_raw > 0.0f ? -inv_len : inv_len;  // face the incoming ray
    const float n0 = gx * sign, n1 = gy * sign, n2 = gz * sign;
    const float dn = d0 * n0 + d1 * n1 + d2 * n2;
    const float nx = rays.ddx[0][i] * n0 + rays.ddx[1][i] * n1 + rays.ddx[2][i] * n2;
    const float ny = rays.ddy[0][i] * n0 + rays.ddy[1][i] * n1 + rays.ddy[2][i] * n2;
    const bool oblique = dn != 0.0f;
    const float inv_dn = 1.0f / (oblique ? dn : 1.0f);
    const float kx = oblique ? t * nx * inv_dn : 0.0f;
    const float ky = oblique ? t * ny * inv_dn : 0.0f;
    shading.normal[0][i] = n0;
    shading.normal[1][i] = n1;
    shading.normal[2][i] = n2;
    shading.p_in_nav[0][i] = pose.p_in_nav[0] + t * d0;
    shading.p_in_nav[1][i] = pose.p_in_nav[1] + t * d1;
    shading.p_in_nav[2][i] = pose.p_in_nav[2] + t * d2;
    hits.dpdx[0][i] = t * rays.ddx[0][i] - kx * d0;
    hits.dpdx[1][i] = t * rays.ddx[1][i] - kx * d1;
    hits.dpdx[2][i] = t * rays.ddx[2][i] - kx * d2;
    hits.dpdy[0][i] = t * rays.ddy[0][i] - ky * d0;
    hits.dpdy[1][i] = t * rays.ddy[1][i] - ky * d1;
    hits.dpdy[2][i] = t * rays.ddy[2][i] - ky * d2;
  }
}

// (a0 b0 + a1 b1) + a2 b2, the portable order.
__attribute__((target("avx2"))) inline __m256 Dot8(__m256 a0, __m256 a1, __m256 a2, __m256 b0,
                                                   __m256 b1, __m256 b2) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a0, b0), _mm256_mul_ps(a1, b1)),
                       _mm256_mul_ps(a2, b2));
}

// t e - k d: one axis of the footprint on the surface.
__attribute__((target("avx2"))) inline __m256 Footprint8(__m256 t, __m256 e, __m256 k, __m256 d) {
  return _mm256_sub_ps(_mm256_mul_ps(t, e), _mm256_mul_ps(k, d));
}

// PacketHitsPortable, 8 lanes a register, the same operations in the same
// order (so the same bits).
__attribute__((target("avx2"))) void PacketHits8Avx2(const NavFromCameraF& pose,
                                                     const RTCRayHit16& rh, const PacketRays& rays,
                                                     int count, int base, HitLanes& hits,
                                                     ShadingLanes& shading) {
  const __m256i lane =
      _mm256_add_epi32(_mm256_set1_epi32(base), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  const __m256i geom = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rh.hit.geomID + base));
  const __m256 on = _mm256_castsi256_ps(_mm256_andnot_si256(
      _mm256_cmpeq_epi32(geom, _mm256_set1_epi32(static_cast<int>(RTC_INVALID_GEOMETRY_ID))),
      _mm256_cmpgt_epi32(_mm256_set1_epi32(count), lane)));
  const __m256 zero = _mm256_setzero_ps();
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 t = _mm256_and_ps(on, _mm256_loadu_ps(rh.ray.tfar + base));
  const __m256 d0 = _mm256_load_ps(rays.dir[0] + base);
  const __m256 d1 = _mm256_load_ps(rays.dir[1] + base);
  const __m256 d2 = _mm256_load_ps(rays.dir[2] + base);
  const __m256 gx = _mm256_loadu_ps(rh.hit.Ng_x + base);
  const __m256 gy = _mm256_loadu_ps(rh.hit.Ng_y + base);
  const __m256 gz = _mm256_loadu_ps(rh.hit.Ng_z + base);
  const __m256 len2 = Dot8(gx, gy, gz, gx, gy, gz);
  const __m256 use = _mm256_and_ps(on, _mm256_cmp_ps(len2, zero, _CMP_GT_OQ));
  const __m256 inv_len = _mm256_div_ps(one, _mm256_sqrt_ps(_mm256_blendv_ps(one, len2, use)));
  const __m256 dn_raw = _mm256_mul_ps(Dot8(d0, d1, d2, gx, gy, gz), inv_len);
  const __m256 sign = _mm256_blendv_ps(inv_len, _mm256_sub_ps(zero, inv_len),
                                       _mm256_cmp_ps(dn_raw, zero, _CMP_GT_OQ));
  const __m256 n0 = _mm256_mul_ps(gx, sign), n1 = _mm256_mul_ps(gy, sign),
               n2 = _mm256_mul_ps(gz, sign);
  const __m256 dn = Dot8(d0, d1, d2, n0, n1, n2);
  const __m256 x0 = _mm256_load_ps(rays.ddx[0] + base), x1 = _mm256_load_ps(rays.ddx[1] + base),
               x2 = _mm256_load_ps(rays.ddx[2] + base);
  const __m256 y0 = _mm256_load_ps(rays.ddy[0] + base), y1 = _mm256_load_ps(rays.ddy[1] + base),
               y2 = _mm256_load_ps(rays.ddy[2] + base);
  const __m256 nx = Dot8(x0, x1, x2, n0, n1, n2);
  const __m256 ny = Dot8(y0, y1, y2, n0, n1, n2);
  const __m256 oblique = _mm256_cmp_ps(dn, zero, _CMP_NEQ_UQ);
  const __m256 inv_dn = _mm256_div_ps(one, _mm256_blendv_ps(one, dn, oblique));
  const __m256 kx = _mm256_and_ps(oblique, _mm256_mul_ps(_mm256_mul_ps(t, nx), inv_dn));
  const __m256 ky = _mm256_and_ps(oblique, _mm256_mul_ps(_mm256_mul_ps(t, ny), inv_dn));
  _mm256_store_ps(shading.normal[0] + base, n0);
  _mm256_store_ps(shading.normal[1] + base, n1);
  _mm256_store_ps(shading.normal[2] + base, n2);
  _mm256_store_ps(shading.p_in_nav[0] + base,
                  _mm256_add_ps(_mm256_set1_ps(pose.p_in_nav[0]), _mm256_mul_ps(t, d0)));
  _mm256_store_ps(shading.p_in_nav[1] + base,
                  _mm256_add_ps(_mm256_set1_ps(pose.p_in_nav[1]), _mm256_mul_ps(t, d1)));
  _mm256_store_ps(shading.p_in_nav[2] + base,
                  _mm256_add_ps(_mm256_set1_ps(pose.p_in_nav[2]), _mm256_mul_ps(t, d2)));
  _mm256_storeu_ps(hits.dpdx[0] + base, Footprint8(t, x0, kx, d0));
  _mm256_storeu_ps(hits.dpdx[1] + base, Footprint8(t, x1, kx, d1));
  _mm256_storeu_ps(hits.dpdx[2] + base, Footprint8(t, x2, kx, d2));
  _mm256_storeu_ps(hits.dpdy[0] + base, Footprint8(t, y0, ky, d0));
  _mm256_storeu_ps(hits.dpdy[1] + base, Footprint8(t, y1, ky, d1));
  _mm256_storeu_ps(hits.dpdy[2] + base, Footprint8(t, y2, ky, d2));
}

}  // namespace

template <bool kDifferentials>
void FillPrimaryRays(const NavFromCameraF& pose, const CameraRay* row, int x0, int count, bool simd,
                     RTCRayHit16& rh, int* valid, PacketRays& rays) {
  if (!simd || !CpuHasAvx2()) {
    FillPrimaryRaysPortable<kDifferentials>(pose, row, x0, count, rh, valid, rays);
    return;
  }
  FillPrimaryRays8Avx2<kDifferentials>(pose, row, x0, count, 0, rh, valid, rays);
  FillPrimaryRays8Avx2<kDifferentials>(pose, row, x0, count, 8, rh, valid, rays);
}

template void FillPrimaryRays<true>(const NavFromCameraF&, const CameraRay*, int, int, bool,
                                    RTCRayHit16&, int*, PacketRays&);
template void FillPrimaryRays<false>(const NavFromCameraF&, const CameraRay*, int, int, bool,
                                     RTCRayHit16&, int*, PacketRays&);

unsigned PacketHits(const NavFromCameraF& pose, const RTCRayHit16& rh, const PacketRays& rays,
                    int count, bool simd, HitLanes& hits, ShadingLanes& shading) {
  unsigned mask = 0;
  for (int i = 0; i < count; ++i) {
    if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) mask |= 1u << i;
  }
  std::memcpy(hits.geom_id, rh.hit.geomID, sizeof hits.geom_id);
  std::memcpy(hits.prim_id, rh.hit.primID, sizeof hits.prim_id);
  std::memcpy(hits.u, rh.hit.u, sizeof hits.u);
  std::memcpy(hits.v, rh.hit.v, sizeof hits.v);
  if (simd && CpuHasAvx2()) {
    PacketHits8Avx2(pose, rh, rays, count, 0, hits, shading);
    PacketHits8Avx2(pose, rh, rays, count, 8, hits, shading);
  } else {
    PacketHitsPortable(pose, rh, rays, count, hits, shading);
  }
  return mask;
}

static_assert(kPacketSize == kTextureLanes, "a packet of hits is a packet of texture lanes");

}  // namespace geoloc::renderer
