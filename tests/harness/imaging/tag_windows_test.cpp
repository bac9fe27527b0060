// Tag windows (render.region: tags) against full frames, the acceptance of
// docs/renderer.md "Tag windows": over `geoloc check`'s 108 views and every
// frame of both bundled tag scenarios, the windows' pixels are the full
// frame's bytes and the detector finds the same tags (the same set, each
// centre within 0.005 px, the same misses with the same causes). The full
// frame is the independent truth: the same renderer tracing every pixel and
// the detector seeing the whole image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/harness/imaging/tag_grid_check.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/tag_view.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

constexpr double kCentreTolerancePx = 0.005;
// Under the sanitizers (ten times slower or more) every kStride-th view and
// frame is compared: the same code under ASan and UBSan in a bounded time;
// the release suite compares every one.
#ifdef GEOLOC_SANITIZE
constexpr int kStride = 9;
#else
constexpr int kStride = 1;
#endif

std::string Source(const std::string& rel) { return std::string(GEOLOC_SOURCE_DIR) + "/" + rel; }

// Pixels of `windows` (full-image pixels) that differ between the two
// images of the rendered area whose first pixel is (x0, y0).
int DifferingWindowPixels(const renderer::ImageU8& full, const renderer::ImageU8& tags,
                          const std::vector<renderer::PixelWindow>& windows, int x0 = 0,
                          int y0 = 0) {
  int differ = 0;
  const int c = full.channels;
  for (const renderer::PixelWindow& w : windows) {
    for (int y = w.y0 - y0; y < w.y0 - y0 + w.height; ++y) {
      for (int x = (w.x0 - x0) * c; x < (w.x0 - x0 + w.width) * c; ++x) {
        const size_t i = static_cast<size_t>(y) * full.width * c + x;
        differ += full.pixels[i] != tags.pixels[i];
      }
    }
  }
  return differ;
}

// The same detections: one each per (family, id), centres and corners
// within the tolerance.
void ExpectSameDetections(const std::vector<AprilTagDetection>& full,
                          const std::vector<AprilTagDetection>& tags, const std::string& where) {
  ASSERT_EQ(full.size(), tags.size()) << where;
  for (const AprilTagDetection& f : full) {
    const auto t = std::find_if(tags.begin(), tags.end(), [&](const AprilTagDetection& d) {
      return d.family == f.family && d.id == f.id;
    });
    ASSERT_NE(t, tags.end()) << where << ": " << f.family << " id " << f.id << " missing";
    EXPECT_LE((t->centre_px - f.centre_px).norm(), kCentreTolerancePx) << where << " id " << f.id;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LE((t->corners_px[k] - f.corners_px[k]).norm(), kCentreTolerancePx)
          << where << " id " << f.id << " corner " << k;
    }
    EXPECT_EQ(t->hamming, f.hamming) << where;
  }
}

// The rendered source's detections, with the full frame's false positives
// (ids no tag of the world carries) that lie outside every window dropped:
// tag windows do not trace that ground, so they cannot find them. Counts
// what it dropped.
std::vector<AprilTagDetection> WithoutFalsePositivesOutside(
    const std::vector<AprilTagDetection>& full, const std::vector<renderer::TagInstance>& tags,
    const std::vector<renderer::PixelWindow>& windows, int* dropped) {
  std::vector<AprilTagDetection> out;
  for (const AprilTagDetection& d : full) {
    bool known = false;
    for (const renderer::TagInstance& t : tags) {
      known = known || (t.spec.family == d.family && t.spec.id == d.id);
    }
    bool inside = false;
    for (const renderer::PixelWindow& w : windows) {
      inside = inside || (d.centre_px.x() >= w.x0 - 0.5 && d.centre_px.x() < w.x0 + w.width - 0.5 &&
                          d.centre_px.y() >= w.y0 - 0.5 && d.centre_px.y() < w.y0 + w.height - 0.5);
    }
    if (!known && !inside) {
      ++*dropped;
    } else {
      out.push_back(d);
    }
  }
  return out;
}

void ExpectSameSighting(const PointSighting& full, const PointSighting& tags,
                        const std::string& where) {
  EXPECT_EQ(tags.in_view, full.in_view) << where;
  EXPECT_EQ(tags.detected, full.detected) << where;
  EXPECT_EQ(tags.failure, full.failure) << where;
  if (full.detected && tags.detected) {
    EXPECT_LE((tags.measured_px - full.measured_px).norm(), kCentreTolerancePx) << where;
  }
}

// geoloc check's grid, noise off. A view's whole image is up to 37 Mpx (a
// 0.5 m tag 44 px across at 120 m), so the full frame here is the check's
// own window (12 px around the print) widened by 96 px on every side,
// clipped to the image: tag windows inside it against all of it.
TEST(TagWindows, GiveTheFullFramesDetectionsOverTheCheckGrid) {
  AprilTagDetector detector;
  int views = 0, detected = 0, index = 0;
  for (renderer::TagViewCase c : TagAcceptanceGrid(Source("assets/ground_clutter.png"))) {
    if (index++ % kStride != 0) continue;
    c.electrons_at_white = 0.0;
    c.read_noise_e = 0.0;
    c.threads = 2;
    // The view's scenario and pose (RenderTagView renders only a window of it).
    const renderer::TagView view = renderer::RenderTagView(c);
    scenes::Scenario s = view.scenario;
    const int image_w = s.camera.intrinsics.width_px, image_h = s.camera.intrinsics.height_px;
    constexpr int kWiden = 96;
    renderer::PixelWindow area;
    area.x0 = std::max(0, view.window.x0 - kWiden);
    area.y0 = std::max(0, view.window.y0 - kWiden);
    area.width = std::min(image_w, view.window.x0 + view.window.width + kWiden) - area.x0;
    area.height = std::min(image_h, view.window.y0 + view.window.height + kWiden) - area.y0;
    s.render.region = scenes::RenderRegion::kFull;
    const renderer::EmbreeFrameRenderer full(s, 2, area);
    s.render.region = scenes::RenderRegion::kTags;
    const renderer::EmbreeFrameRenderer tags(s, 2, area);
    const renderer::RenderedFrame f = full.RenderAt(view.nav_from_camera, 0);
    const renderer::RenderedFrame t = tags.RenderAt(view.nav_from_camera, 0);
    const std::string where = "view " + std::to_string(views);
    ASSERT_EQ(t.windows.size(), 1u) << where;  // one tag
    // Smaller than the area, so the comparison is not of the same image.
    EXPECT_LT(static_cast<long long>(t.windows[0].width) * t.windows[0].height,
              static_cast<long long>(area.width) * area.height)
        << where;
    EXPECT_EQ(DifferingWindowPixels(f.image, t.image, t.windows, area.x0, area.y0), 0) << where;
    const std::vector<AprilTagDetection> df =
        detector.Detect(f.image.pixels.data(), f.image.width, f.image.height);
    std::vector<renderer::PixelWindow> in_area = t.windows;
    for (renderer::PixelWindow& w : in_area) {
      w.x0 -= area.x0;
      w.y0 -= area.y0;
    }
    const std::vector<AprilTagDetection> dt =
        detector.DetectInWindows(t.image.pixels.data(), t.image.width, t.image.height, in_area);
    ExpectSameDetections(df, dt, where);
    detected += !df.empty();
    ++views;
  }
  EXPECT_EQ(views, (108 + kStride - 1) / kStride);
  EXPECT_EQ(detected, views);  // the comparison is over detections, not over misses
}

// Every frame of both bundled tag scenarios through the rendered source,
// noise off: the same detections of every tag (GOI, target, clutter) and the
// same sightings, misses and their causes. The one difference allowed, and
// counted: a false positive of the full frame (an id no world tag carries)
// in ground that no window covers.
TEST(TagWindows, GiveTheFullFramesDetectionsOnEveryFrameOfTheBundledScenarios) {
  for (const char* file : {"scenes/tags/overflight_tags.yaml", "scenes/tags/loiter_tags.yaml"}) {
    SCOPED_TRACE(file);
    const std::vector<std::string> quiet = {"render.noise.electrons_at_white=0",
                                            "render.noise.read_noise_e=0"};
    std::vector<std::string> full_sets = quiet, tags_sets = quiet;
    full_sets.push_back("render.region=full");
    tags_sets.push_back("render.region=tags");
    const scenes::Scenario full_scenario = scenes::LoadScenario(Source(file), full_sets);
    const scenes::Scenario tags_scenario = scenes::LoadScenario(Source(file), tags_sets);
    RenderedObservationSource full(full_scenario, 1, 0, RenderedSourceOptionsFor(full_scenario, 2));
    RenderedObservationSource tags(tags_scenario, 1, 0, RenderedSourceOptionsFor(tags_scenario, 2));
    ASSERT_EQ(full.frame_count(), tags.frame_count());
    int detections = 0, misses = 0, empty_frames = 0, false_positives_outside = 0, compared = 0;
    for (int k = 0; k < full.frame_count(); k += kStride) {
      ++compared;
      const std::string where = std::string(file) + " frame " + std::to_string(k);
      const FrameObservation f = full.Observe(k);
      const FrameObservation t = tags.Observe(k);
      EXPECT_EQ(tags.last_frame().region, scenes::RenderRegion::kTags);
      EXPECT_EQ(DifferingWindowPixels(full.last_frame().image, tags.last_frame().image,
                                      tags.last_frame().windows),
                0)
          << where;
      int dropped = 0;
      ExpectSameDetections(
          WithoutFalsePositivesOutside(full.last_detections(), full.renderer().mesh().tags,
                                       tags.last_frame().windows, &dropped),
          tags.last_detections(), where);
      ExpectSameSighting(f.goi, t.goi, where + " goi");
      ExpectSameSighting(f.target, t.target, where + " target");
      EXPECT_EQ(tags.last_stats().unknown_detections,
                full.last_stats().unknown_detections - dropped)
          << where;
      false_positives_outside += dropped;
      detections += static_cast<int>(full.last_detections().size());
      misses += !f.goi.detected + !f.target.detected;
      empty_frames += tags.last_frame().windows.empty();
    }
    // What was compared: detections and misses both.
    EXPECT_GT(detections, compared / 2);
    EXPECT_GT(misses, 0);
    std::printf(
        "%s: %d of %d frames, %d detections, %d misses compared, %d frames with no window; %d "
        "false positives of the full frames outside the windows\n",
        file, compared, full.frame_count(), detections, misses, empty_frames,
        false_positives_outside);
    EXPECT_LE(false_positives_outside, 2);
  }
}

// With noise on, the windows are still the full frame's bytes: each pixel's
// noise is a function of (seed, frame, pixel) alone (develop.h).
TEST(TagWindows, WithNoiseTheWindowsAreTheFullFramesBytes) {
  const std::string file = Source("scenes/tags/overflight_tags.yaml");
  scenes::Scenario s = scenes::LoadScenario(file, {"render.region=full"});
  const renderer::EmbreeFrameRenderer full(s, 2);
  s = scenes::LoadScenario(file, {"render.region=tags"});
  const renderer::EmbreeFrameRenderer tags(s, 2);
  ASSERT_GT(s.render.noise.electrons_at_white, 0.0);
  for (const int k : {45, 62, 100}) {
    const renderer::RenderedFrame f = full.Render(k);
    const renderer::RenderedFrame t = tags.Render(k);
    ASSERT_FALSE(t.windows.empty()) << "frame " << k;
    EXPECT_EQ(DifferingWindowPixels(f.image, t.image, t.windows), 0) << "frame " << k;
  }
}

}  // namespace
}  // namespace geoloc::harness
