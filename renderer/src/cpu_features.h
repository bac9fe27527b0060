#pragma once
// Which instruction sets the running CPU has, asked once. The AVX2 kernels
// of the renderer's packet path are chosen with it; each has a portable twin
// that gives the same bits.
namespace geoloc::renderer {

inline bool CpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

}  // namespace geoloc::renderer
