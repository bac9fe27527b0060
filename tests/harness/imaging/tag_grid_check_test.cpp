// CheckTagView checks its options before anything renders, in the options'
// words (the CLI's `geoloc check --threads` has its own message), and the
// grid's summary holds each backend to the bounds docs/renderer.md states.
#include "geoloc/harness/imaging/tag_grid_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace geoloc::harness {
namespace {

TEST(TagCheckOptions, CheckedAtTheEntryPoint) {
  AprilTagDetector detector;
  TagCheckOptions bad;
  bad.threads = 0;
  ASSERT_FALSE(bad.Check().empty());
  try {
    CheckTagView(renderer::TagViewCase{}, bad, detector);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "TagCheckOptions: threads must be >= 1");
  }
}

// Views that both backends detect, with the given centre errors (pixels).
std::vector<TagCheckResult> Views(const std::vector<double>& embree_px,
                                  const std::vector<double>& osmesa_px,
                                  const std::vector<double>& between_px) {
  std::vector<TagCheckResult> out(embree_px.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].embree_detected = out[i].osmesa_detected = true;
    out[i].embree_centre_px = embree_px[i];
    out[i].osmesa_centre_px = osmesa_px[i];
    out[i].between_px = between_px[i];
    out[i].grey_diff = 0.5;
  }
  return out;
}

TEST(SummariseTagGrid, BothBackendsAreHeldToTheRmsAndMaxBoundsAndToEachOther) {
  // One view at 0.12 px from the truth (over the old per-view 0.1 px bound,
  // under the detector's own 0.294 px worst case) among good ones passes.
  const std::vector<double> good(30, 0.03);
  std::vector<double> e = good, o = good, b = good;
  e[0] = 0.12;
  o[1] = 0.11;
  b[2] = 0.14;
  TagGridSummary s = SummariseTagGrid(Views(e, o, b), true);
  EXPECT_TRUE(s.failures.empty()) << s.failures.front();
  EXPECT_NEAR(s.osmesa_centre_rms_px, std::sqrt((29 * 0.03 * 0.03 + 0.11 * 0.11) / 30), 1e-12);
  EXPECT_DOUBLE_EQ(s.between_max_px, 0.14);

  b[2] = 0.16;  // the backends 0.16 px apart on one view: over 0.15 px max
  s = SummariseTagGrid(Views(e, o, b), true);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_EQ(s.failures[0], "osmesa vs embree: centre 0.160 px max (bound 0.15)");

  // 0.06 px apart everywhere: over 0.05 px rms though every view is under the max.
  s = SummariseTagGrid(Views(good, good, std::vector<double>(30, 0.06)), true);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_EQ(s.failures[0], "osmesa vs embree: centre 0.060 px rms (bound 0.05)");

  // OSMesa at 0.31 px from the truth on one view: over its 0.3 px max.
  o[1] = 0.31;
  b[2] = 0.03;
  s = SummariseTagGrid(Views(e, o, b), true);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_EQ(s.failures[0], "osmesa: centre 0.310 px max (bound 0.30)");

  // Without --backends the OSMesa figures are not looked at.
  EXPECT_TRUE(SummariseTagGrid(Views(e, o, b), false).failures.empty());
}

}  // namespace
}  // namespace geoloc::harness
