#include "geoloc/scenes/camera_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <stdexcept>

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

CameraIntrinsics Pinhole() {
  CameraIntrinsics k;
  k.width_px = 640;
  k.height_px = 480;
  k.fx_px = 800.0;
  k.fy_px = 790.0;
  k.cx_px = 320.3;
  k.cy_px = 240.7;
  return k;
}

CameraIntrinsics Distorted() {
  CameraIntrinsics k;
  k.width_px = 640;
  k.height_px = 480;
  k.fx_px = 500.0;
  k.fy_px = 505.0;
  k.cx_px = 319.5;
  k.cy_px = 239.5;
  k.distortion = {-0.2, 0.05, 1e-3, -5e-4, 0.0};
  return k;
}

// Pixels on a grid over the whole image, its border included.
std::vector<Eigen::Vector2d> ImageGrid(const CameraIntrinsics& k, int steps) {
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      pixels.emplace_back(-0.5 + k.width_px * static_cast<double>(i) / steps,
                          -0.5 + k.height_px * static_cast<double>(j) / steps);
    }
  }
  return pixels;
}

TEST(CameraModel, ZeroDistortionMatchesAnalyticPinhole) {
  const CameraIntrinsics k = Pinhole();
  const CameraModel camera(k);
  const std::vector<Eigen::Vector3d> points = {
      {0.0, 0.0, 1.0}, {0.3, -0.2, 2.0}, {-1.5, 0.7, 10.0}, {4.0, 3.0, 5.0}, {-0.01, 0.02, 0.1}};
  for (const Eigen::Vector3d& p : points) {
    const std::optional<Eigen::Vector2d> pixel = camera.Project(p);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->x(), k.fx_px * p.x() / p.z() + k.cx_px, 1e-9);
    EXPECT_NEAR(pixel->y(), k.fy_px * p.y() / p.z() + k.cy_px, 1e-9);

    const Eigen::Vector2d xy = camera.NormalizedFromPixel(*pixel);
    EXPECT_NEAR(xy.x(), p.x() / p.z(), 1e-9);
    EXPECT_NEAR(xy.y(), p.y() / p.z(), 1e-9);
  }
}

TEST(CameraModel, PointsNotInFrontDoNotProject) {
  const CameraModel camera(Pinhole());
  EXPECT_FALSE(camera.Project({0.1, 0.2, 0.0}).has_value());
  EXPECT_FALSE(camera.Project({0.1, 0.2, -3.0}).has_value());
}

TEST(CameraModel, ProjectAgreesWithOpenCv) {
  const CameraIntrinsics k = Distorted();
  const CameraModel camera(k);
  std::vector<cv::Point3d> object;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      object.emplace_back(0.2 * i, 0.15 * j, 1.0 + 0.1 * (i + 3));
    }
  }
  const cv::Matx33d matrix(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const std::vector<double> coefficients = {k.distortion.k1, k.distortion.k2, k.distortion.p1,
                                            k.distortion.p2, k.distortion.k3};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), matrix, coefficients, expected);
  for (size_t n = 0; n < object.size(); ++n) {
    const std::optional<Eigen::Vector2d> pixel =
        camera.Project({object[n].x, object[n].y, object[n].z});
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->x(), expected[n].x, 1e-12);
    EXPECT_NEAR(pixel->y(), expected[n].y, 1e-12);
  }
}

TEST(CameraModel, DistortionRoundTripAcrossTheImage) {
  const CameraIntrinsics k = Distorted();
  const CameraModel camera(k);
  const std::vector<Eigen::Vector2d> pixels = ImageGrid(k, 64);
  const std::vector<Eigen::Vector2d> normalized = camera.NormalizedFromPixels(pixels);
  ASSERT_EQ(normalized.size(), pixels.size());
  double worst_px = 0.0;
  for (size_t n = 0; n < pixels.size(); ++n) {
    const Eigen::Vector2d back = camera.PixelFromNormalized(normalized[n]);
    worst_px = std::max(worst_px, (back - pixels[n]).norm());
  }
  EXPECT_LT(worst_px, 1e-6);

  // The single-pixel call is the same computation.
  const Eigen::Vector2d corner(-0.5, -0.5);
  EXPECT_LT((camera.PixelFromNormalized(camera.NormalizedFromPixel(corner)) - corner).norm(), 1e-6);
  // And the other way round, normalized -> pixel -> normalized.
  const Eigen::Vector2d xy(0.45, -0.3);
  EXPECT_LT((camera.NormalizedFromPixel(camera.PixelFromNormalized(xy)) - xy).norm(), 1e-9);
}

// Bit for bit (a NaN equals a NaN of the same bits).
bool SameBits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// The batched calls the synthetic source and CollectObservations use
// (issue 13) give each point exactly what the one-point calls give: the
// Monte Carlo figures must not change by a bit.
TEST(CameraModel, BatchedCallsAreThePerPointOnesBitForBit) {
  for (const CameraIntrinsics& k : {Pinhole(), Distorted()}) {
    const CameraModel camera(k);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 300; ++i) {
      // A deterministic spread over and beyond the image, some behind the
      // camera or on its plane.
      const double u = std::sin(1.7 * i), v = std::cos(2.3 * i), w = std::sin(0.37 * i);
      points.emplace_back(0.9 * u * (5.0 + 40.0 * w), 0.7 * v * (5.0 + 40.0 * w),
                          i % 17 == 0 ? 0.0 : 40.0 * w);
    }
    const std::vector<std::optional<Eigen::Vector2d>> all = camera.ProjectAll(points);
    ASSERT_EQ(all.size(), points.size());
    std::vector<Eigen::Vector2d> pixels;
    int behind = 0;
    for (size_t n = 0; n < points.size(); ++n) {
      const std::optional<Eigen::Vector2d> one = camera.Project(points[n]);
      ASSERT_EQ(all[n].has_value(), one.has_value()) << n;
      if (!one) {
        ++behind;
        continue;
      }
      EXPECT_TRUE(SameBits(all[n]->x(), one->x())) << n;
      EXPECT_TRUE(SameBits(all[n]->y(), one->y())) << n;
      pixels.push_back(*one);
    }
    EXPECT_GT(behind, 20);
    const std::vector<Eigen::Vector2d> normalized = camera.NormalizedFromPixels(pixels);
    ASSERT_EQ(normalized.size(), pixels.size());
    for (size_t n = 0; n < pixels.size(); ++n) {
      const Eigen::Vector2d one = camera.NormalizedFromPixel(pixels[n]);
      EXPECT_TRUE(SameBits(normalized[n].x(), one.x())) << n;
      EXPECT_TRUE(SameBits(normalized[n].y(), one.y())) << n;
    }
  }
  EXPECT_TRUE(CameraModel(Pinhole()).ProjectAll({}).empty());
}

// Without distortion NormalizedFromPixels skips OpenCV (its iterations
// change nothing there; camera_model.cpp) and must give cv::undistortPoints'
// bits: pixels over the image and far beyond, the principal point itself
// (a zero result: +0 as OpenCV gives it), sub-ulp offsets around it, both
// the bundled paper cameras' intrinsics and odd ones.
TEST(CameraModel, ZeroDistortionUndistortionIsOpenCvsBitForBit) {
  std::vector<CameraIntrinsics> cameras = {Pinhole()};
  cameras.push_back(CameraIntrinsics::FromFieldOfView(1024, 1024, 30.0, true));
  cameras.push_back(CameraIntrinsics::FromFieldOfView(1280, 960, 62.0, false));
  CameraIntrinsics odd = Pinhole();
  odd.fx_px = 1234.567891;
  odd.fy_px = 0.3333333333;
  odd.cx_px = -7.125;
  odd.cy_px = 1e5 / 3.0;
  cameras.push_back(odd);
  int compared = 0;
  for (const CameraIntrinsics& k : cameras) {
    const CameraModel camera(k);
    std::vector<Eigen::Vector2d> pixels = ImageGrid(k, 40);
    for (int i = 0; i < 2000; ++i) {
      pixels.emplace_back(k.width_px * (3.0 * std::sin(0.731 * i) + 0.5),
                          k.height_px * (3.0 * std::cos(1.913 * i) + 0.5));
    }
    pixels.emplace_back(k.cx_px, k.cy_px);
    pixels.emplace_back(std::nextafter(k.cx_px, -1e9), std::nextafter(k.cy_px, 1e9));
    pixels.emplace_back(-1e7, 1e7);
    const std::vector<Eigen::Vector2d> ours = camera.NormalizedFromPixels(pixels);
    std::vector<cv::Point2d> src, dst;
    for (const Eigen::Vector2d& p : pixels) src.emplace_back(p.x(), p.y());
    const cv::Matx33d matrix(k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0);
    cv::undistortPoints(
        src, dst, matrix, cv::Matx<double, 5, 1>(0.0, 0.0, 0.0, 0.0, 0.0), cv::noArray(),
        cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
    ASSERT_EQ(ours.size(), dst.size());
    for (size_t n = 0; n < dst.size(); ++n) {
      ASSERT_TRUE(SameBits(ours[n].x(), dst[n].x))
          << "u " << pixels[n].x() << ": " << ours[n].x() << " vs " << dst[n].x;
      ASSERT_TRUE(SameBits(ours[n].y(), dst[n].y))
          << "v " << pixels[n].y() << ": " << ours[n].y() << " vs " << dst[n].y;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4 * (41 * 41 + 2000 + 3));
}

TEST(CameraModel, NormalizedFromPixelsOfNothingIsEmpty) {
  const CameraModel camera(Distorted());
  EXPECT_TRUE(camera.NormalizedFromPixels({}).empty());
}

TEST(CameraModel, RayFromPixelIsUnitAndReprojects) {
  const CameraIntrinsics k = Distorted();
  const CameraModel camera(k);
  for (const Eigen::Vector2d& pixel : ImageGrid(k, 8)) {
    const Eigen::Vector3d ray = camera.RayFromPixel(pixel);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    EXPECT_GT(ray.z(), 0.0);
    const std::optional<Eigen::Vector2d> back = camera.Project(7.0 * ray);
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - pixel).norm(), 1e-6);
  }
}

TEST(CameraModel, InImageUsesTheOpenCvPixelBorder) {
  const CameraModel camera(Pinhole());  // 640 x 480
  EXPECT_TRUE(camera.InImage({-0.5, -0.5}));
  EXPECT_TRUE(camera.InImage({639.5, 479.5}));
  EXPECT_FALSE(camera.InImage({-0.51, 10.0}));
  EXPECT_FALSE(camera.InImage({10.0, 479.51}));
  EXPECT_FALSE(camera.InImage({639.6, 10.0}));
  EXPECT_TRUE(camera.InImage({10.0, 10.0}, 10.5));
  EXPECT_FALSE(camera.InImage({9.9, 10.0}, 10.5));
  EXPECT_FALSE(camera.InImage({629.1, 10.0}, 10.5));
}

TEST(CameraIntrinsics, CheckNamesTheField) {
  EXPECT_EQ(Pinhole().Check(), "");

  CameraIntrinsics k = Pinhole();
  k.width_px = 0;
  EXPECT_THAT(k.Check(), HasSubstr("width_px must be > 0 (got 0)"));
  k = Pinhole();
  k.height_px = -2;
  EXPECT_THAT(k.Check(), HasSubstr("height_px must be > 0 (got -2)"));
  k = Pinhole();
  k.fx_px = -5.0;
  EXPECT_THAT(k.Check(), HasSubstr("fx_px must be finite and > 0 (got -5)"));
  k = Pinhole();
  k.fy_px = std::numeric_limits<double>::infinity();
  EXPECT_THAT(k.Check(), HasSubstr("fy_px"));
  k = Pinhole();
  k.cx_px = std::nan("");
  EXPECT_THAT(k.Check(), HasSubstr("cx_px must be finite"));
  k = Pinhole();
  k.cy_px = std::numeric_limits<double>::infinity();
  EXPECT_THAT(k.Check(), HasSubstr("cy_px must be finite"));
  k = Pinhole();
  k.distortion.p2 = std::nan("");
  EXPECT_THAT(k.Check(), HasSubstr("distortion.p2 must be finite"));
}

TEST(CameraModel, ConstructorRejectsInvalidIntrinsics) {
  CameraIntrinsics k = Pinhole();
  k.fx_px = 0.0;
  try {
    const CameraModel camera(k);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), k.Check());
  }
}

TEST(CameraIntrinsics, FromHorizontalFieldOfViewReachesTheImageEdge) {
  const CameraIntrinsics k = CameraIntrinsics::FromFieldOfView(1024, 768, 30.0, true);
  EXPECT_EQ(k.width_px, 1024);
  EXPECT_EQ(k.height_px, 768);
  EXPECT_DOUBLE_EQ(k.fx_px, 512.0 / std::tan(15.0 * kPi / 180.0));
  EXPECT_DOUBLE_EQ(k.fy_px, k.fx_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 511.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 383.5);
  EXPECT_TRUE(k.distortion.IsZero());

  const CameraModel camera(k);
  const double edge = std::tan(15.0 * kPi / 180.0);
  const std::optional<Eigen::Vector2d> right = camera.Project({edge, 0.0, 1.0});
  const std::optional<Eigen::Vector2d> left = camera.Project({-edge, 0.0, 1.0});
  ASSERT_TRUE(right && left);
  EXPECT_NEAR(right->x(), 1023.5, 1e-9);
  EXPECT_NEAR(left->x(), -0.5, 1e-9);
  EXPECT_NEAR(right->y(), 383.5, 1e-9);
}

TEST(CameraIntrinsics, FromVerticalFieldOfViewReachesTheImageEdge) {
  const CameraIntrinsics k = CameraIntrinsics::FromFieldOfView(640, 480, 40.0, false);
  const CameraModel camera(k);
  const double edge = std::tan(20.0 * kPi / 180.0);
  const std::optional<Eigen::Vector2d> bottom = camera.Project({0.0, edge, 1.0});
  const std::optional<Eigen::Vector2d> top = camera.Project({0.0, -edge, 1.0});
  ASSERT_TRUE(bottom && top);
  EXPECT_NEAR(bottom->y(), 479.5, 1e-9);
  EXPECT_NEAR(top->y(), -0.5, 1e-9);
  EXPECT_NEAR(bottom->x(), 319.5, 1e-9);
}

}  // namespace
}  // namespace geoloc::scenes
