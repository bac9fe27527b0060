// The multi-detector pipeline (harness/frame_pipeline.h) against the serial
// one: the same frames, detections (bit for bit, in the same order), image
// bytes and observations for any number of detectors; errors of rendering
// surface from Next(); skipped frames restart the pipeline at the frame
// asked for.
#include "geoloc/harness/imaging/frame_pipeline.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

scenes::Scenario SmallOverflight() {
  // Full frames at 1 spp and 2 Hz: about 67 frames with the tags in view
  // in a third of them.
  return scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
      {"render.spp=1", "camera.frame_rate_hz=2", "render.region=full", "detector.quad_decimate=2"});
}

struct FrameRecord {
  std::vector<std::uint8_t> image;
  std::vector<AprilTagDetection> detections;
  FrameObservation observation;
};

std::vector<FrameRecord> Observed(const scenes::Scenario& s, int detectors, bool prefetch,
                                  const std::vector<int>& frames) {
  RenderedSourceOptions options = RenderedSourceOptionsFor(s, 2);
  options.detectors = detectors;
  options.prefetch = prefetch;
  RenderedObservationSource source(s, 1, 0, options);
  std::vector<FrameRecord> out;
  for (const int k : frames) {
    FrameRecord r;
    r.observation = source.Observe(k);
    r.image = source.last_frame().image.pixels;
    r.detections = source.last_detections();
    out.push_back(std::move(r));
  }
  return out;
}

void ExpectSameSighting(const PointSighting& a, const PointSighting& b) {
  EXPECT_EQ(a.detected, b.detected);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_EQ(a.measured_px.x(), b.measured_px.x());
  EXPECT_EQ(a.measured_px.y(), b.measured_px.y());
  EXPECT_EQ(a.truth_px.x(), b.truth_px.x());
  EXPECT_EQ(a.truth_px.y(), b.truth_px.y());
}

void ExpectSame(const std::vector<FrameRecord>& serial, const std::vector<FrameRecord>& other) {
  ASSERT_EQ(serial.size(), other.size());
  for (size_t i = 0; i < serial.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(serial[i].observation.frame_index));
    EXPECT_EQ(serial[i].observation.frame_index, other[i].observation.frame_index);
    EXPECT_EQ(serial[i].image, other[i].image);
    ASSERT_EQ(serial[i].detections.size(), other[i].detections.size());
    for (size_t d = 0; d < serial[i].detections.size(); ++d) {
      const AprilTagDetection& a = serial[i].detections[d];
      const AprilTagDetection& b = other[i].detections[d];
      EXPECT_EQ(a.family, b.family);
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.hamming, b.hamming);
      EXPECT_EQ(a.decision_margin, b.decision_margin);
      EXPECT_EQ(a.centre_px.x(), b.centre_px.x());
      EXPECT_EQ(a.centre_px.y(), b.centre_px.y());
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(a.corners_px[c].x(), b.corners_px[c].x());
        EXPECT_EQ(a.corners_px[c].y(), b.corners_px[c].y());
      }
    }
    ExpectSameSighting(serial[i].observation.goi, other[i].observation.goi);
    ExpectSameSighting(serial[i].observation.target, other[i].observation.target);
  }
}

TEST(FramePipeline, SeveralDetectorsGiveTheSerialPipelinesDetections) {
#ifdef GEOLOC_SANITIZE
  GTEST_SKIP() << "rendering 4 x 67 frames under the sanitizers takes too long; the release "
                  "suite runs this test";
#endif
  const scenes::Scenario s = SmallOverflight();
  std::vector<int> all(static_cast<size_t>(scenes::FrameCount(s)));
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  const std::vector<FrameRecord> serial = Observed(s, 1, false, all);
  int detections = 0;
  for (const FrameRecord& r : serial) detections += static_cast<int>(r.detections.size());
  ASSERT_GE(detections, 20) << "the test needs frames with tags";
  for (const int detectors : {2, 3}) {
    SCOPED_TRACE(std::to_string(detectors) + " detectors");
    ExpectSame(serial, Observed(s, detectors, true, all));
  }
  SCOPED_TRACE("one detector, render overlapping detection");
  ExpectSame(serial, Observed(s, 1, true, all));
}

TEST(FramePipeline, SkippedFramesRestartAtTheFrameAskedFor) {
#ifdef GEOLOC_SANITIZE
  GTEST_SKIP() << "rendering under the sanitizers takes too long; the release suite runs this";
#endif
  const scenes::Scenario s = SmallOverflight();
  const int n = scenes::FrameCount(s);
  const std::vector<int> frames = {0, 1, n / 2 - 3, n / 2 - 2, n / 2, n / 2 + 1, n - 1};
  ExpectSame(Observed(s, 1, false, frames), Observed(s, 2, true, frames));
}

TEST(FramePipeline, RenderErrorsSurfaceFromNext) {
  AprilTagDetectorOptions detector;
  FramePipeline pipeline(
      [](int k) -> renderer::RenderedFrame {
        if (k == 3) throw std::runtime_error("frame 3 failed");
        renderer::RenderedFrame f;
        f.frame = k;
        f.region = scenes::RenderRegion::kTags;  // no windows: nothing to detect
        f.image.width = 8;
        f.image.height = 8;
        f.image.channels = 1;
        f.image.pixels.assign(64, 0);
        return f;
      },
      detector, 2, 0, 6);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(pipeline.Next().frame.frame, k);
  EXPECT_THROW(pipeline.Next(), std::runtime_error);
}

TEST(FramePipeline, RejectsNoDetectors) {
  EXPECT_THROW(FramePipeline([](int) { return renderer::RenderedFrame(); }, {}, 0, 0, 1),
               std::invalid_argument);
  RenderedSourceOptions options;
  options.detectors = 0;
  EXPECT_NE(options.Check(), "");
}

}  // namespace
}  // namespace geoloc::harness
