// The detector wrapper, checked without the renderer: tags drawn directly in
// pixel space (exact area coverage) are found where they were drawn, in
// OpenCV's pixel convention (AprilTag's +0.5 px removed).
#include "geoloc/harness/imaging/apriltag_detector.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "geoloc/renderer/apriltag_family.h"

namespace geoloc::harness {
namespace {

// Homography taking tag-quad coordinates (x, y in [-1, 1], AprilTag's
// corner order (-1, 1), (1, 1), (1, -1), (-1, -1)) to the pixel corners.
Eigen::Matrix3d QuadHomography(const std::array<Eigen::Vector2d, 4>& px) {
  const double tx[4] = {-1, 1, 1, -1}, ty[4] = {1, 1, -1, -1};
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double u = px[k].x(), v = px[k].y();
    a.row(2 * k) << tx[k], ty[k], 1, 0, 0, 0, -u * tx[k], -u * ty[k];
    a.row(2 * k + 1) << 0, 0, 0, tx[k], ty[k], 1, -v * tx[k], -v * ty[k];
    b(2 * k) = u;
    b(2 * k + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = a.fullPivLu().solve(b);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return m;
}

// Grey image of tag `id` whose detected quad has the given pixel corners;
// each pixel the mean of 16 x 16 point samples of the hard-edged print.
std::vector<std::uint8_t> DrawTag(const renderer::AprilTagFamily& family, int id, int width,
                                  int height, const std::array<Eigen::Vector2d, 4>& corners) {
  const std::vector<std::uint8_t> cells = family.Render(id, 1);
  const int n = family.total_width();
  const double border = 0.5 * (n - family.width_at_border());
  const Eigen::Matrix3d to_tag = QuadHomography(corners).inverse();
  std::vector<std::uint8_t> image(static_cast<size_t>(width) * height);
  constexpr int kSub = 16;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      double sum = 0.0;
      for (int b = 0; b < kSub; ++b) {
        for (int a = 0; a < kSub; ++a) {
          const Eigen::Vector3d p(i - 0.5 + (a + 0.5) / kSub, j - 0.5 + (b + 0.5) / kSub, 1.0);
          const Eigen::Vector3d t = to_tag * p;
          // Cell coordinates: x right, y down the printed tag.
          const double cx = (t.x() / t.z() + 1.0) * 0.5 * family.width_at_border() + border;
          const double cy = (t.y() / t.z() + 1.0) * 0.5 * family.width_at_border() + border;
          // Tag y is +1 at the printed bottom (p[0] is the bottom-left corner).
          double value = 0.3;  // background
          if (cx >= 0 && cx < n && cy >= 0 && cy < n) {
            value = cells[static_cast<int>(cy) * n + static_cast<int>(cx)] ? 0.8 : 0.03;
          }
          sum += value;
        }
      }
      image[static_cast<size_t>(j) * width + i] =
          static_cast<std::uint8_t>(std::lround(255.0 * sum / (kSub * kSub)));
    }
  }
  return image;
}

TEST(AprilTagDetector, AxisAlignedTagIsFoundInOpenCvPixels) {
  renderer::AprilTagFamily family("tag36h11");
  // Black square from pixel boundary 19.5 to 59.5 (OpenCV: pixel i spans [i-0.5, i+0.5]).
  const std::array<Eigen::Vector2d, 4> corners = {
      Eigen::Vector2d(19.5, 59.5), Eigen::Vector2d(59.5, 59.5), Eigen::Vector2d(59.5, 19.5),
      Eigen::Vector2d(19.5, 19.5)};
  const auto image = DrawTag(family, 3, 80, 80, corners);
  AprilTagDetector detector;
  const auto found = detector.Detect(image.data(), 80, 80);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 3);
  EXPECT_EQ(found[0].family, "tag36h11");
  EXPECT_EQ(found[0].hamming, 0);
  EXPECT_GT(found[0].decision_margin, 50.0);
  // AprilTag's own quad fit puts hard, pixel-aligned edges about 0.1 px low
  // (measured: corners at 19.375 for 19.5, 59.36..59.42 for 59.5), so the
  // tolerance is 0.2 px; a slip of the 0.5 px convention would fail it.
  EXPECT_NEAR(found[0].centre_px.x(), 39.5, 0.2);
  EXPECT_NEAR(found[0].centre_px.y(), 39.5, 0.2);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR((found[0].corners_px[k] - corners[k]).norm(), 0.0, 0.2)
        << "corner " << k << ": " << found[0].corners_px[k].transpose();
  }
}

// The detector's own accuracy, with no renderer in the way: 48 tags drawn by
// exact area coverage at varied rotation, foreshortening, size and sub-pixel
// position. Its rms is what every rendered check is compared with; its
// maximum shows where a per-tag bound meets the detector's floor (docs/
// renderer.md: the backends' 0.1 px bound over 108 views).
TEST(AprilTagDetector, ObliqueTagsSetTheDetectorsOwnAccuracy) {
  renderer::AprilTagFamily family("tag36h11");
  AprilTagDetector detector;
  double sq = 0.0, sq_centre = 0.0, max_centre = 0.0;
  int n = 0;
  constexpr int kCases = 48;
  for (int k = 0; k < kCases; ++k) {
    const double a = 0.3 + 0.131 * k;
    const double sx = 16.0 + (k % 4) * 3.0, sy = sx * (0.5 + 0.1 * (k % 5));  // foreshortened
    const Eigen::Vector2d c(60.0 + 0.37 * (k % 7) / 7.0 * 2.7, 40.0 + 0.53 * (k % 11) / 11.0 * 1.9);
    const Eigen::Vector2d ex(std::cos(a), std::sin(a)), ey(-std::sin(a), std::cos(a));
    const std::array<Eigen::Vector2d, 4> corners = {c - sx * ex + sy * ey, c + sx * ex + sy * ey,
                                                    c + sx * ex - sy * ey, c - sx * ex - sy * ey};
    const auto image = DrawTag(family, 11, 120, 80, corners);
    const auto found = detector.Detect(image.data(), 120, 80);
    ASSERT_EQ(found.size(), 1u) << "case " << k;
    sq_centre += (found[0].centre_px - c).squaredNorm();
    max_centre = std::max(max_centre, (found[0].centre_px - c).norm());
    for (int i = 0; i < 4; ++i) {
      sq += (found[0].corners_px[i] - corners[i]).squaredNorm();
      ++n;
    }
  }
  std::printf("pixel-space tags (%d): centre rms %.3f px, max %.3f px; corner rms %.3f px\n",
              kCases, std::sqrt(sq_centre / kCases), max_centre, std::sqrt(sq / n));
  EXPECT_LT(std::sqrt(sq_centre / kCases), 0.1);
  EXPECT_LT(std::sqrt(sq / n), 0.3);
}

TEST(AprilTagDetector, BadOptionsAndFamilies) {
  AprilTagDetectorOptions o;
  o.families = {"tag37h11"};
  try {
    AprilTagDetector d(o);
    FAIL() << "accepted an unknown family";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tag37h11"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tag36h11"), std::string::npos);  // lists the known
  }
  o = AprilTagDetectorOptions();
  o.quad_decimate = 0.5;
  EXPECT_NE(o.Check(), "");
  EXPECT_THROW(AprilTagDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace geoloc::harness
