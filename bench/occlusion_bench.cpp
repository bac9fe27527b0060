// The sidecar's line of sight, SceneMesh::Occluded (its BVH, occlusion_bvh.h)
// against SceneMesh::OccludedBruteForce (every triangle) on the same
// segments in the same run: camera-to-ground segments as the sidecar casts
// them (from 20-60 m above the ground to a point on it, t_max 1 - 1e-4),
// over
//   /0: the bundled terrain scene (scenes/tags/terrain_tags.yaml: a 121 x 181
//       heightmap with its tags, 43 k triangles),
//   /1: a 513 x 513 heightmap of rolling hills (524 k triangles), built in
//       memory.
// Prints each time per segment, the ratio brute force / index, and how many
// of the segments the two disagree on (0: the index answers as the brute
// force), with the index's build time.
//   ./build/release/bench/occlusion_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;

constexpr int kSegments = 400;

renderer::SceneMesh Hills(int side) {
  scenes::HeightGrid g;
  g.rows = g.cols = side;
  g.resolution_m = 1.0;
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      g.down_m.push_back(-8.0 * std::sin(0.05 * r) * std::cos(0.037 * c) -
                         3.0 * std::sin(0.21 * c));
    }
  }
  renderer::SceneMesh mesh;
  renderer::Surface ground;
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      ground.positions.push_back(static_cast<float>(g.NorthOf(r)));
      ground.positions.push_back(static_cast<float>(g.EastOf(c)));
      ground.positions.push_back(static_cast<float>(g.Down(r, c)));
    }
  }
  for (int r = 0; r + 1 < side; ++r) {
    for (int c = 0; c + 1 < side; ++c) {
      const std::uint32_t a = r * side + c, b = a + 1, d = a + side + 1, e = a + side;
      ground.indices.insert(ground.indices.end(), {a, d, b, a, e, d});
    }
  }
  mesh.triangle_count = ground.indices.size() / 3;
  mesh.surfaces.push_back(std::move(ground));
  mesh.terrain = scenes::Terrain::FromGrid(std::move(g));
  const auto t0 = std::chrono::steady_clock::now();
  mesh.BuildOcclusionIndex();
  std::printf("  hills %d x %d: index of %zu nodes built in %.3f s\n", side, side,
              mesh.occlusion_index->node_count(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return mesh;
}

renderer::SceneMesh Bundled() {
  return renderer::BuildSceneMesh(
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/terrain_tags.yaml",
                           {"world.ground.texture=\"\""}));
}

void BM_Occlusion(benchmark::State& state) {
  const renderer::SceneMesh mesh = state.range(0) == 0 ? Bundled() : Hills(513);
  const scenes::HeightGrid& g = mesh.terrain.grid();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> north(g.NorthOf(g.rows - 1), g.NorthOf(0));
  std::uniform_real_distribution<double> east(g.EastOf(0), g.EastOf(g.cols - 1));
  std::uniform_real_distribution<double> up(20.0, 60.0);
  std::vector<Eigen::Vector3d> from, to;
  for (int i = 0; i < kSegments; ++i) {
    const double n0 = north(rng), e0 = east(rng), n1 = north(rng), e1 = east(rng);
    from.emplace_back(n0, e0, mesh.terrain.DownAt(n0, e0) - up(rng));
    to.emplace_back(n1, e1, mesh.terrain.DownAt(n1, e1));
  }
  double brute_s = 0.0, index_s = 0.0;
  int disagree = 0, blocked = 0;
  for (auto _ : state) {
    std::vector<char> a(kSegments), b(kSegments);
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kSegments; ++i)
      a[i] = mesh.OccludedBruteForce(from[i], to[i] - from[i], 1 - 1e-4);
    auto t1 = std::chrono::steady_clock::now();
    // The index's queries are microseconds: 100 rounds for a stable time.
    for (int round = 0; round < 100; ++round) {
      for (int i = 0; i < kSegments; ++i) b[i] = mesh.Occluded(from[i], to[i] - from[i], 1 - 1e-4);
    }
    auto t2 = std::chrono::steady_clock::now();
    brute_s = std::chrono::duration<double>(t1 - t0).count() / kSegments;
    index_s = std::chrono::duration<double>(t2 - t1).count() / (100.0 * kSegments);
    disagree = blocked = 0;
    for (int i = 0; i < kSegments; ++i) {
      disagree += a[i] != b[i];
      blocked += a[i];
    }
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count);
  state.counters["brute_us"] = brute_s * 1e6;
  state.counters["index_us"] = index_s * 1e6;
  state.counters["ratio"] = brute_s / index_s;
  state.counters["disagree"] = disagree;
  std::printf(
      "%s, %zu triangles, %d segments (%d blocked): brute force %.1f us, index %.2f us a segment; "
      "ratio %.0f; disagreements %d\n",
      state.range(0) == 0 ? "terrain_tags" : "hills 513 x 513", mesh.triangle_count, kSegments,
      blocked, brute_s * 1e6, index_s * 1e6, brute_s / index_s, disagree);
}

}  // namespace

BENCHMARK(BM_Occlusion)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK_MAIN();
