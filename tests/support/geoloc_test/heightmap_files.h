#pragma once
// Heightmap files for the terrain tests, written with GDAL (the library
// the reader uses, but through its writers: what a user's tools produce).
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace geoloc::test {

struct HeightImage {
  int rows = 0;
  int cols = 0;
  GDALDataType type = GDT_UInt16;
  std::vector<double> values;  // row 0 = north edge
  // GeoTIFF only: the pixel size (0 = no geotransform), an EPSG code (0 = no CRS),
  // a no-data value (has_nodata).
  double pixel_m = 0.0;
  int epsg = 0;
  bool has_nodata = false;
  double nodata = 0.0;
  std::vector<std::string> creation_options;  // the driver's, "TILED=YES", "BLOCKXSIZE=256"
};

// Writes `image` as `driver` ("PNG", "GTiff") to `path`; throws on failure.
inline void WriteHeightImage(const std::string& path, const HeightImage& image,
                             const std::string& driver) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* out = GetGDALDriverManager()->GetDriverByName(driver.c_str());
  if (!mem || !out) throw std::runtime_error("GDAL has no " + driver + " driver");
  GDALDataset* d = mem->Create("", image.cols, image.rows, 1, image.type, nullptr);
  std::vector<double> v = image.values;
  if (d->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, image.cols, image.rows, v.data(), image.cols,
                                    image.rows, GDT_Float64, 0, 0, nullptr) != CE_None) {
    GDALClose(d);
    throw std::runtime_error("RasterIO write failed");
  }
  if (image.pixel_m > 0.0) {
    double gt[6] = {500000.0, image.pixel_m, 0.0, 150000.0, 0.0, -image.pixel_m};
    d->SetGeoTransform(gt);
  }
  if (image.epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(image.epsg);
    d->SetSpatialRef(&srs);
  }
  if (image.has_nodata) d->GetRasterBand(1)->SetNoDataValue(image.nodata);
  std::vector<char*> options;
  for (const std::string& o : image.creation_options)
    options.push_back(const_cast<char*>(o.c_str()));
  options.push_back(nullptr);
  GDALDataset* f = out->CreateCopy(path.c_str(), d, FALSE, options.data(), nullptr, nullptr);
  GDALClose(d);
  if (!f) throw std::runtime_error("GDAL could not write " + path);
  GDALClose(f);
}

}  // namespace geoloc::test
