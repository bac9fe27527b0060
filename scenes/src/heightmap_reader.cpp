#include "geoloc/scenes/heightmap_reader.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <system_error>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::scenes {
namespace {

// GDAL's errors go to its last-error message, not to stderr, while we read.
class QuietGdal {
 public:
  QuietGdal() { CPLPushErrorHandler(CPLQuietErrorHandler); }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

std::string Fail(const std::string& path, const std::string& what) {
  return path + ": world.ground.file: " + what;
}

}  // namespace

HeightSamples ReadHeightSamples(const std::string& path) {
  try {
    CheckInputFile(path, kMaxImageFileBytes, "heightmap");
  } catch (const InputError& e) {
    throw InputError(std::string("world.ground.file: ") + e.what() +
                     "; name a heightmap file, relative to the scenario file");
  }
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  const QuietGdal quiet;
  CPLErrorReset();
  // Only the documented formats: GDAL's other drivers would read any of
  // some 200 formats, among them a VRT, whose XML names other files (any
  // path on the machine, or a URL through /vsicurl/) that GDAL would then
  // read as the heights, and an ASCII grid or netCDF the docs never promise.
  const char* const kDrivers[] = {"PNG", "GTiff", nullptr};
  const std::unique_ptr<GDALDataset, DatasetCloser> data(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDrivers, nullptr, nullptr)));
  if (!data) {
    // No format guess here: identifying with every driver would run the
    // parsers the allow-list keeps out.
    throw InputError(Fail(path, std::string("GDAL cannot read it as a PNG or TIFF (") +
                                    CPLGetLastErrorMsg() +
                                    "); give a 16-bit greyscale PNG or TIFF, or a GeoTIFF "
                                    "(convert another format with gdal_translate -of GTiff)"));
  }
  if (data->GetRasterCount() != 1) {
    throw InputError(Fail(path, "it has " + std::to_string(data->GetRasterCount()) +
                                    " bands; a heightmap has one (save it as greyscale, "
                                    "without alpha)"));
  }
  GDALRasterBand* band = data->GetRasterBand(1);
  const GDALDataType type = band->GetRasterDataType();
  switch (type) {
    case GDT_UInt16:
    case GDT_Int16:
    case GDT_UInt32:
    case GDT_Int32:
    case GDT_Float32:
    case GDT_Float64:
      break;
    default:
      throw InputError(Fail(
          path, std::string("its samples are ") + GDALGetDataTypeName(type) +
                    "; a heightmap needs 16-bit (or 32-bit, float) samples, 8 bits giving only "
                    "256 levels: save it as a 16-bit greyscale PNG or TIFF"));
  }
  const int cols = data->GetRasterXSize(), rows = data->GetRasterYSize();
  if (rows < 2 || cols < 2 || rows > kMaxHeightmapSide || cols > kMaxHeightmapSide ||
      static_cast<long long>(rows) * cols > kMaxHeightmapSamples) {
    throw InputError(
        Fail(path, "it is " + std::to_string(cols) + " x " + std::to_string(rows) +
                       " samples; a heightmap has 2.." + std::to_string(kMaxHeightmapSide) +
                       " along each side and at most " + std::to_string(kMaxHeightmapSamples) +
                       " in all: resample it (gdal_translate -outsize)"));
  }
  // GDAL reads a TIFF a whole block (tile or strip) at a time, allocated at
  // the size the header declares, however small the raster: a 2 x 2 map
  // declaring 16 x 67108880 tiles made it allocate 8.6 GB (heightmap_fuzz).
  // A block of an in-bounds map needs no more samples than the map may have.
  int block_cols = 0, block_rows = 0;
  band->GetBlockSize(&block_cols, &block_rows);
  if (block_cols < 1 || block_rows < 1 ||
      static_cast<long long>(block_cols) * block_rows > kMaxHeightmapSamples) {
    throw InputError(Fail(path, "its blocks (tiles or strips) are " + std::to_string(block_cols) +
                                    " x " + std::to_string(block_rows) +
                                    " samples, more than the " +
                                    std::to_string(kMaxHeightmapSamples) +
                                    " a whole heightmap may have; rewrite it with smaller blocks "
                                    "(gdal_translate -co TILED=YES)"));
  }
  HeightSamples s;
  s.rows = rows;
  s.cols = cols;
  double gt[6];
  if (data->GetGeoTransform(gt) == CE_None) {
    // !(a <= b) refuses NaN; an infinite pixel size would pass the
    // squareness test (inf - inf is NaN) and is refused by name here.
    if (gt[2] != 0.0 || gt[4] != 0.0 || !(gt[1] > 0.0) || !(gt[5] < 0.0) || !std::isfinite(gt[1]) ||
        !std::isfinite(gt[5]) || !(std::abs(gt[1] + gt[5]) <= 1e-9 * gt[1])) {
      throw InputError(Fail(path, "its geotransform is not north-up with square pixels (pixel " +
                                      std::to_string(gt[1]) + " x " + std::to_string(gt[5]) +
                                      ", rotation " + std::to_string(gt[2]) + ", " +
                                      std::to_string(gt[4]) +
                                      "); warp it north-up (gdalwarp -tr RES RES)"));
    }
    const OGRSpatialReference* crs = data->GetSpatialRef();
    if (crs && !(crs->IsProjected() && std::abs(crs->GetLinearUnits() - 1.0) < 1e-12)) {
      throw InputError(
          Fail(path, "its CRS is not projected in metres (" +
                         std::string(crs->GetName() ? crs->GetName() : "unnamed") +
                         "); reproject it to a metric CRS (gdalwarp -t_srs EPSG:<UTM zone>)"));
    }
    s.resolution_m = gt[1];
  }
  s.values.resize(static_cast<size_t>(rows) * cols);
  if (band->RasterIO(GF_Read, 0, 0, cols, rows, s.values.data(), cols, rows, GDT_Float64, 0, 0,
                     nullptr) != CE_None) {
    throw InputError(
        Fail(path, std::string("reading its samples failed (") + CPLGetLastErrorMsg() + ")"));
  }
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  if (has_nodata) {
    for (size_t i = 0; i < s.values.size(); ++i) {
      if (s.values[i] == nodata || (std::isnan(nodata) && std::isnan(s.values[i]))) {
        throw InputError(Fail(path, "sample (row " + std::to_string(i / cols) + ", column " +
                                        std::to_string(i % cols) + ") is no-data (" +
                                        std::to_string(nodata) +
                                        "); fill the holes first (gdal_fillnodata.py)"));
      }
    }
  }
  return s;
}

namespace {

// The decoded samples of the last few heightmap files, by (path, size,
// modification time): a file rewritten between two reads is decoded again.
struct CachedSamples {
  std::string path;
  std::uintmax_t size = 0;
  std::filesystem::file_time_type modified;
  std::shared_ptr<const HeightSamples> samples;
};
constexpr size_t kCachedFiles = 4;
std::mutex cache_mutex;
std::deque<CachedSamples> cache;  // newest first
long long decoded = 0;

std::shared_ptr<const HeightSamples> Samples(const std::string& path) {
  std::error_code size_error, time_error;
  const std::uintmax_t size = std::filesystem::file_size(path, size_error);
  const std::filesystem::file_time_type modified =
      std::filesystem::last_write_time(path, time_error);
  const std::lock_guard<std::mutex> lock(cache_mutex);
  if (!size_error && !time_error) {
    for (const CachedSamples& c : cache) {
      if (c.path == path && c.size == size && c.modified == modified) return c.samples;
    }
  }
  // Decoded under the lock: two threads asking for one file read it once.
  auto samples = std::make_shared<const HeightSamples>(ReadHeightSamples(path));
  ++decoded;
  if (!size_error && !time_error) {
    cache.push_front({path, size, modified, samples});
    if (cache.size() > kCachedFiles) cache.pop_back();
  }
  return samples;
}

}  // namespace

HeightGrid ReadHeightmap(const Scenario& scenario) {
  const std::string path = ResolveScenarioPath(scenario, scenario.world.ground.file);
  return PlaceHeightmap(scenario.world.ground, *Samples(path), path);
}

long long HeightmapFilesDecoded() {
  const std::lock_guard<std::mutex> lock(cache_mutex);
  return decoded;
}

Terrain LoadTerrain(const Scenario& scenario) {
  const GroundSpec& ground = scenario.world.ground;
  const std::string source = scenario.source_path.empty() ? "<scenario>" : scenario.source_path;
  if (ground.kind != GroundKind::kHeightmap) {
    Terrain t = Terrain::FromGround(ground);
    const std::string p = CheckTagsOnTerrain(scenario.world.tags, t);
    if (!p.empty()) throw InputError(source + ": " + p);
    return t;
  }
  HeightGrid grid = ReadHeightmap(scenario);
  const std::string p = CheckTagsOnTerrain(scenario.world.tags, Terrain::FromGrid(grid));
  if (!p.empty()) throw InputError(source + ": " + p);
  PressTagPads(scenario.world.tags, &grid);
  return Terrain::FromGrid(std::move(grid));
}

}  // namespace geoloc::scenes
