// libFuzzer target: the heightmap reader (geoloc_heightmap_io, GDAL) on the
// input written to a private temporary file, then the scenario's path on
// what it returns: scenes::ReadHeightSamples, PlaceHeightmap (as
// ReadHeightmap does for world.ground.file), a tag on the map's centre
// checked and pressed (CheckTagsOnTerrain, PressTagPads, as LoadTerrain
// does) and Terrain::DownAt across the grid. The extension follows the
// input's magic bytes: .png for a PNG signature, .tif for a TIFF (II*\0,
// MM\0*) or BigTIFF (II+\0, MM\0+) header; any other input is named .png
// or .tif by the parity of its first byte, so that both names reach GDAL's
// open with content that is neither (the reader must refuse it). Seeds are
// plain PNG and TIFF/GeoTIFF files; so is a crash artifact (give it the
// extension its magic says).
//
// Expected: samples within the reader's documented bounds (2..8192 a side,
// at most 2048^2 in all, one value per sample) that place into a finite
// grid, or geoloc::scenes::InputError. Anything else (another exception, a
// broken bound, a crash, a sanitizer report, a hang, an allocation over
// libFuzzer's -malloc_limit_mb) is a finding.
//
// PNG chunks carry CRCs (libpng checks them); the custom mutator repairs them
// after each mutation (fuzz::FixPngCrcs), as texture_fuzz's does. TIFF has none.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "geoloc/scenes/heightmap_reader.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/terrain.h"

namespace {

const char* ExtensionFor(const std::uint8_t* data, std::size_t size) {
  const auto starts = [&](const char* magic, std::size_t n) {
    return size >= n && std::memcmp(data, magic, n) == 0;
  };
  if (starts("\x89PNG", 4)) return ".png";
  if (starts("II*\0", 4) || starts("MM\0*", 4) || starts("II+\0", 4) || starts("MM\0+", 4)) {
    return ".tif";
  }
  return size > 0 && (data[0] & 1) ? ".tif" : ".png";
}

// A broken promise of the reader: print it and abort, which libFuzzer
// reports as a crash with the input saved.
[[noreturn]] void Broken(const std::string& what) {
  std::fprintf(stderr, "heightmap_fuzz: the reader broke its contract: %s\n", what.c_str());
  std::abort();
}

void CheckSamples(const geoloc::scenes::HeightSamples& s) {
  using geoloc::scenes::kMaxHeightmapSamples;
  using geoloc::scenes::kMaxHeightmapSide;
  if (s.rows < 2 || s.cols < 2 || s.rows > kMaxHeightmapSide || s.cols > kMaxHeightmapSide ||
      static_cast<long long>(s.rows) * s.cols > kMaxHeightmapSamples) {
    Broken("returned " + std::to_string(s.cols) + " x " + std::to_string(s.rows) + " samples");
  }
  if (s.values.size() != static_cast<std::size_t>(s.rows) * s.cols) {
    Broken(std::to_string(s.values.size()) + " values for " + std::to_string(s.rows * s.cols) +
           " samples");
  }
  if (!(s.resolution_m >= 0.0)) Broken("resolution_m " + std::to_string(s.resolution_m));
}

void CheckGrid(const geoloc::scenes::HeightGrid& g) {
  if (!(g.resolution_m > 0.0 && std::isfinite(g.resolution_m))) {
    Broken("placed with resolution_m " + std::to_string(g.resolution_m));
  }
  if (g.down_m.size() != static_cast<std::size_t>(g.rows) * g.cols) Broken("grid size");
  for (const double d : g.down_m) {
    if (!std::isfinite(d)) Broken("a placed sample is not finite");
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int /*seed*/) {
  size = LLVMFuzzerMutate(data, size, max_size);
  geoloc::fuzz::FixPngCrcs(data, size);
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace scenes = geoloc::scenes;
  const std::string path = geoloc::fuzz::WriteTempFile(data, size, ExtensionFor(data, size));
  try {
    const scenes::HeightSamples samples = scenes::ReadHeightSamples(path);
    CheckSamples(samples);
    scenes::GroundSpec ground;
    ground.kind = scenes::GroundKind::kHeightmap;
    ground.file = path;
    // A PNG or TIFF has no pixel size of its own: the scenario gives one.
    ground.resolution_m = samples.resolution_m > 0.0 ? 0.0 : 1.0;
    ground.height_scale_m = 0.001;
    scenes::HeightGrid grid = scenes::PlaceHeightmap(ground, samples, path);
    CheckGrid(grid);
    // The map's height on every vertex and between them (both triangles of
    // a cell), as the terrain consumers ask for it.
    const scenes::Terrain unpressed = scenes::Terrain::FromGrid(grid);
    const int step_r = std::max(1, grid.rows / 16), step_c = std::max(1, grid.cols / 16);
    for (int r = 0; r + 1 < grid.rows; r += step_r) {
      for (int c = 0; c + 1 < grid.cols; c += step_c) {
        const double n = grid.NorthOf(r) - 0.25 * grid.resolution_m;
        const double e = grid.EastOf(c) + 0.75 * grid.resolution_m;
        if (!std::isfinite(unpressed.DownAt(grid.NorthOf(r), grid.EastOf(c))) ||
            !std::isfinite(unpressed.DownAt(n, e))) {
          Broken("DownAt is not finite inside the grid");
        }
      }
    }
    // A tag on the centre, at the height there: checked, then pressed.
    scenes::TagSpec tag;
    tag.size_m = 0.2 * grid.resolution_m;
    tag.p_in_nav = Eigen::Vector3d(grid.centre_north_m, grid.centre_east_m,
                                   unpressed.DownAt(grid.centre_north_m, grid.centre_east_m));
    const std::vector<scenes::TagSpec> tags{tag};
    if (scenes::CheckTagsOnTerrain(tags, unpressed).empty()) {
      scenes::PressTagPads(tags, &grid);
      CheckGrid(grid);
    }
    geoloc::fuzz::Accepted();
  } catch (const scenes::InputError& e) {
    geoloc::fuzz::Rejected(e);
    // A clear rejection of bad input.
  }
  return 0;
}
