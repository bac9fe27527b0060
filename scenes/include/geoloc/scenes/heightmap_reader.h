#pragma once
// Reads a heightmap terrain file (world.ground.file) with GDAL: a
// single-band 16-bit PNG or TIFF (unsigned or signed), or a GeoTIFF of
// 16-bit, 32-bit or float samples. One reader for every format (GDAL reads
// PNG and TIFF as well as GeoTIFF; its other drivers are not used, so a VRT
// cannot make it read another file), in its own library (geoloc_heightmap_io)
// so that only the commands that read a heightmap link GDAL (the image
// module, which has it through OpenImageIO anyway).
//
// A GeoTIFF's geotransform gives the pixel size: it must be north-up
// (no rotation terms), with square pixels, in a projected CRS whose unit is
// the metre (or no CRS); its geographic position is not used: the map is
// placed by world.ground.north_m / east_m (docs/scenario-format.md). Its
// no-data samples are refused (fill them first), as are 8-bit images (256
// levels are too coarse for a height) and more than one band.
#include <string>

#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain.h"

namespace geoloc::scenes {

// The samples of `path`. Throws InputError naming `path` and what to fix.
HeightSamples ReadHeightSamples(const std::string& path);

// The scenario's heightmap grid, its file resolved against the scenario
// file (ResolveScenarioPath), placed (PlaceHeightmap); no pads pressed. The
// file is decoded once per process and version: its samples are kept by
// resolved path, size and modification time (the last few files), so that
// the scene mesh (BuildSceneMesh) and the scenario's terrain
// (harness::ScenarioTerrain) of one run share one read.
HeightGrid ReadHeightmap(const Scenario& scenario);

// How many heightmap files this process has decoded for ReadHeightmap (and
// so LoadTerrain): what the cache saves, for tests.
long long HeightmapFilesDecoded();

// The terrain the scenario's tags stand on, pads pressed (terrain.h):
// reads the heightmap (the only kind that needs a file), checks the tags
// on it (CheckTagsOnTerrain). Throws InputError naming the scenario file and
// the field. A glTF ground gives a Terrain without heights (its mesh is read
// by renderer::LoadGltfTerrain, renderer/gltf_terrain.h).
Terrain LoadTerrain(const Scenario& scenario);

}  // namespace geoloc::scenes
