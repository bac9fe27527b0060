#include "geoloc/renderer/camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

// The sub-pixel samples are interpolated from the undistorted pixel centres:
// they must match the model's own undistortion of each sample position to
// the table's float resolution (one ulp, or 1e-9 near zero), under strong
// distortion too.
TEST(Camera, InterpolatedSamplesMatchTheModelsUndistortion) {
  scenes::CameraIntrinsics k = scenes::CameraIntrinsics::FromFieldOfView(96, 72, 60.0, true);
  k.distortion = {-0.3, 0.08, 0.002, -0.001, 0.0};
  const scenes::CameraModel model(k);
  for (int spp : {4, 9}) {
    const TabulatedCamera camera(model, spp, PixelWindow{10, 6, 70, 50});
    std::vector<Eigen::Vector2d> pixels;
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 70; ++x) {
        for (int s = 0; s < spp; ++s) {
          pixels.push_back(Eigen::Vector2d(10 + x, 6 + y) + camera.SampleOffset(s));
        }
      }
    }
    const std::vector<Eigen::Vector2d> direct = model.NormalizedFromPixels(pixels);
    const auto ulp = [](float v) { return std::abs(std::nextafter(v, INFINITY) - v); };
    double worst_px = 0.0;
    size_t i = 0;
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 70; ++x) {
        for (int s = 0; s < spp; ++s, ++i) {
          const CameraRay& r = camera.Ray(x, y, s);
          const float dx = static_cast<float>(direct[i].x());
          const float dy = static_cast<float>(direct[i].y());
          ASSERT_LE(std::abs(r.x - dx), ulp(dx) + 1e-9f)
              << "spp " << spp << " pixel " << x << "," << y;
          ASSERT_LE(std::abs(r.y - dy), ulp(dy) + 1e-9f)
              << "spp " << spp << " pixel " << x << "," << y;
          const Eigen::Vector2d back = model.PixelFromNormalized(Eigen::Vector2d(r.x, r.y));
          worst_px = std::max(worst_px, (back - pixels[i]).norm());
        }
      }
    }
    // What the float table itself resolves (a float ray of x ~ 0.6 at f ~ 83 px).
    EXPECT_LT(worst_px, 2e-5) << "spp " << spp;
  }
}

// The pixel centres come from a grid of undistorted nodes (camera.cpp
// UndistortedCentres): at the bundled lens and a large image the grid is
// coarse, under a strong lens on a small image it is fine, and either way
// every centre is within the stated 1e-5 px (plus the float table's own
// resolution) of the model's undistortion.
TEST(Camera, CentresFromTheUndistortedGridMatchTheModel) {
  struct Case {
    const char* name;
    int width, height;
    double fov_deg;
    scenes::Distortion distortion;
  };
  for (const Case& c :
       {Case{"bundled lens, 1280 x 960", 1280, 960, 30.0, {-0.05, 0.01, 0, 0, 0}},
        Case{"strong lens, 640 x 480", 640, 480, 60.0, {-0.3, 0.08, 0.002, -0.001, 0.0}}}) {
    SCOPED_TRACE(c.name);
    scenes::CameraIntrinsics k =
        scenes::CameraIntrinsics::FromFieldOfView(c.width, c.height, c.fov_deg, true);
    k.distortion = c.distortion;
    const scenes::CameraModel model(k);
    const TabulatedCamera camera(model, 1);
    std::vector<Eigen::Vector2i> at;
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        const bool border = x < 3 || y < 3 || x >= c.width - 3 || y >= c.height - 3;
        if (border || (x % 7 == 0 && y % 5 == 0)) at.emplace_back(x, y);
      }
    }
    std::vector<Eigen::Vector2d> pixels;
    for (const Eigen::Vector2i& p : at) pixels.emplace_back(p.x(), p.y());
    const std::vector<Eigen::Vector2d> direct = model.NormalizedFromPixels(pixels);
    double worst_px = 0.0;
    for (size_t i = 0; i < at.size(); ++i) {
      const CameraRay& r = camera.Ray(at[i].x(), at[i].y(), 0);
      const double ulp = std::max(std::abs(std::nextafter(r.x, INFINITY) - r.x),
                                  std::abs(std::nextafter(r.y, INFINITY) - r.y));
      const double err = std::max(std::abs(r.x - direct[i].x()), std::abs(r.y - direct[i].y()));
      worst_px = std::max(worst_px, (err - ulp) * k.fx_px);
    }
    EXPECT_LT(worst_px, 1e-5) << "grid step " << camera.grid_step_px() << " px";
    if (c.width == 1280) {
      EXPECT_GE(camera.grid_step_px(), 8);  // what makes set-up cheap
    } else {
      EXPECT_LT(camera.grid_step_px(), 16);  // the check refined the grid
    }
    std::cout << c.name << ": grid step " << camera.grid_step_px() << " px, worst " << worst_px
              << " px beyond the float table\n";
  }
}

}  // namespace
}  // namespace geoloc::renderer
