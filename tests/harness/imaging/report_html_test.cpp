// report.html's building blocks against independent truths: the error
// ellipse against its defining quadratic form and geo_exports' semi-axes,
// the escaping against the JSON parser, the study's representative run
// against the Monte Carlo's own run, the frame crops against the frame.
// The page in a browser: tests/cli/report.sh.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "geoloc/harness/imaging/run_report_html.h"
#include "geoloc/harness/io/html_report.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/outputs/geo_exports.h"
#include "geoloc/harness/outputs/top_view.h"
#include "geoloc/harness/study/study_report.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

using nlohmann::json;

TEST(ErrorEllipseOutline, PointsLieOnTheSigmaContourWithGeoExportsAxes) {
  Eigen::Matrix2d p;
  p << 4.0, 1.5, 1.5, 1.0;
  const Eigen::Vector2d c(10.0, -3.0);
  for (double sigma : {1.0, 2.0}) {
    const EllipseOutline e = ErrorEllipseOutline(c, p, sigma, 36);
    ASSERT_TRUE(e.ok) << e.message;
    ASSERT_EQ(e.points.size(), 37u);
    EXPECT_EQ(e.points.front(), e.points.back());  // closed
    const Eigen::Matrix2d inv = p.inverse();
    for (const Eigen::Vector2d& x : e.points) {
      EXPECT_NEAR((x - c).dot(inv * (x - c)), sigma * sigma, 1e-9);
    }
    Eigen::Matrix3d p3 = Eigen::Matrix3d::Identity();
    p3.topLeftCorner<2, 2>() = p;
    const HorizontalEllipse g = EllipseFromCovariance(p3);  // a second implementation
    EXPECT_NEAR(e.semi_major_m, sigma * g.semi_major_m, 1e-12);
    EXPECT_NEAR(e.semi_minor_m, sigma * g.semi_minor_m, 1e-12);
  }
}

TEST(ErrorEllipseOutline, DegenerateCovarianceIsAnErrorNotANaN) {
  Eigen::Matrix2d singular;
  singular << 1.0, 1.0, 1.0, 1.0;
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 0.0, 0.0, -1.0;
  Eigen::Matrix2d nan = Eigen::Matrix2d::Identity();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.0, 1.0;
  for (const Eigen::Matrix2d& p : {singular, indefinite, nan, asymmetric}) {
    const EllipseOutline e = ErrorEllipseOutline(Eigen::Vector2d::Zero(), p);
    EXPECT_FALSE(e.ok);
    EXPECT_FALSE(e.message.empty());
    EXPECT_TRUE(e.points.empty());
  }
}

TEST(ScriptSafeJson, HoldsNoMarkupAndParsesBackToTheSameValue) {
  const json value = {{"name", "</script><script>alert(1)</script><!-- & -->"},
                      {"text", "a\nb \"quoted\" ü"},
                      {"n", 0.1}};
  const std::string text = ScriptSafeJson(value);
  EXPECT_EQ(text.find_first_of("<>&"), std::string::npos) << text;
  EXPECT_EQ(json::parse(text), value);
}

TEST(HtmlEscape, EscapesTheFiveMarkupCharacters) {
  EXPECT_EQ(HtmlEscape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&apos;&lt;/a&gt;");
}

// Counts the occurrences of `needle` in `hay`.
int Count(const std::string& hay, const std::string& needle) {
  int n = 0;
  for (size_t at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
  return n;
}

TEST(HtmlReport, InputCannotOpenOrCloseAnElement) {
  const std::string hostile = "</script><script>x()</script></figure><figure id=\"a\">";
  HtmlReport page(hostile);
  page.Paragraph(hostile);
  page.Table({hostile}, {{hostile}});
  page.Figure("a b", hostile, {{"title", hostile}, {"mark", "point"}}, hostile);
  page.Figure("a b", "second", {{"mark", "point"}}, "");
  page.Preformatted(hostile);
  const std::string html = page.Html();
  // Only the page's own elements: the three libraries, the drawing script
  // and one spec per figure.
  EXPECT_EQ(Count(html, "<script"), 3 + 1 + 2);
  EXPECT_EQ(Count(html, "</script>"), 3 + 1 + 2);
  EXPECT_EQ(Count(html, "<figure"), 2);
  EXPECT_EQ(Count(html, "</figure>"), 2);
  EXPECT_EQ(page.figures(), 2);
  EXPECT_NE(html.find("<figure id=\"a-b\">"), std::string::npos);    // the id made safe
  EXPECT_NE(html.find("<figure id=\"a-b-2\">"), std::string::npos);  // and unique
  // The spec reads back whole from its element.
  const std::string open = "<script type=\"application/json\" class=\"spec\">";
  const size_t at = html.find(open) + open.size();
  const json spec = json::parse(html.substr(at, html.find("</script>", at) - at));
  EXPECT_EQ(spec["title"], hostile);
}

TEST(RerunStudyRun, GivesTheMonteCarloRunsEstimates) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  MonteCarloOptions o;
  o.runs = 3;
  o.seed = 7;
  o.threads = 2;
  const MonteCarloResult mc = RunMonteCarlo(s, o);
  ASSERT_EQ(mc.runs.size(), 3u);
  for (std::uint64_t i : {0u, 2u}) {
    const RepresentativeRun r = RerunStudyRun(s, o, 0, i);
    ASSERT_EQ(r.result.methods.size(), mc.runs[i].methods.size());
    for (size_t m = 0; m < r.result.methods.size(); ++m) {
      const MethodResult& a = r.result.methods[m];
      const MethodResult& b = mc.runs[i].methods[m];
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.ok, b.ok);
      EXPECT_EQ(a.target_in_nav, b.target_in_nav) << a.name << " run " << i;  // bit for bit
      EXPECT_EQ(a.yaw_bias_deg, b.yaw_bias_deg);
    }
    EXPECT_EQ(static_cast<int>(r.observations.frames.size()), r.observations.frames_flown);
  }
}

TEST(FrameSnapshotCollector, CropsAreTheFramesPixelsAroundTheTagAndBounded) {
  renderer::ImageU8 image;
  image.width = 640;
  image.height = 480;
  image.pixels.resize(640 * 480);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u)
      image.pixels[v * 640 + u] = static_cast<std::uint8_t>(u * 7 + v * 3);
  }
  FrameSnapshotCollector collector(2);
  const int frames = 300;
  for (int k = 0; k < frames; ++k) {
    FrameObservation f;
    f.frame_index = k;
    // The tag grows from 10 px to 400 px across: big ones are subsampled.
    const double half = 5.0 + 195.0 * k / (frames - 1);
    const Eigen::Vector2d centre(320.0, 240.0);
    f.goi.in_view = f.goi.detected = f.goi.truth_corners = f.goi.detected_corners = k >= 10;
    f.goi.truth_px = f.goi.measured_px = centre;
    const Eigen::Vector2d d[4] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    for (int i = 0; i < 4; ++i) {
      f.goi.truth_corners_px[i] = centre + d[i];
      f.goi.detected_corners_px[i] = centre + d[i] + Eigen::Vector2d(0.5, -0.5);
    }
    collector.Offer(f, image);
  }
  const std::vector<FrameSnapshot> picked = collector.Pick();
  ASSERT_EQ(picked.size(), 2u);          // two of the GOI, none of the never-detected target
  EXPECT_EQ(picked[0].frame_index, 10);  // the first detection
  EXPECT_GT(picked[1].frame_index, frames - 20);  // near the last
  for (const FrameSnapshot& s : picked) {
    EXPECT_EQ(s.object, "goi");
    EXPECT_LE(s.crop.width, kSnapshotMaxSidePx);
    EXPECT_LE(s.crop.height, kSnapshotMaxSidePx);
    for (int y = 0; y < s.crop.height; ++y) {
      for (int x = 0; x < s.crop.width; ++x) {
        const int u = s.u0_px + s.step * x, v = s.v0_px + s.step * y;
        ASSERT_EQ(s.crop.pixels[y * s.crop.width + x], image.pixels[v * 640 + u]);
      }
    }
  }
  EXPECT_EQ(picked[0].step, 1);
  EXPECT_GT(picked[1].step, 1);
}

}  // namespace
}  // namespace geoloc::harness
