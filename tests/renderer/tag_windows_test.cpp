// Tag windows' geometry (tag_windows.h) against independent truths: the
// merge against a pixel-by-pixel union, the windows against each tag's
// analytic corners (ProjectTag) and the margin, the composed image against
// its documented background and border, a frame with no tag in view, and the
// OSMesa backend's refusal of the mode.
#include "geoloc/renderer/tag_windows.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/osmesa_frame_renderer.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::renderer {
namespace {

std::string Source(const std::string& rel) { return std::string(GEOLOC_SOURCE_DIR) + "/" + rel; }

std::set<std::pair<int, int>> Pixels(const std::vector<PixelWindow>& windows) {
  std::set<std::pair<int, int>> out;
  for (const PixelWindow& w : windows) {
    for (int y = w.y0; y < w.y0 + w.height; ++y) {
      for (int x = w.x0; x < w.x0 + w.width; ++x) out.insert({x, y});
    }
  }
  return out;
}

TEST(TagWindows, MergedWindowsCoverTheInputsAndDoNotOverlap) {
  // A chain (a-b overlap, b-c overlap), one apart, one that only touches.
  const std::vector<PixelWindow> in = {
      {0, 0, 10, 10}, {8, 8, 10, 10}, {16, 2, 4, 30}, {40, 40, 5, 5}, {45, 40, 5, 5}};
  const std::vector<PixelWindow> out = MergeOverlapping(in);
  const auto covered = Pixels(out);
  for (const auto& p : Pixels(in)) EXPECT_TRUE(covered.count(p)) << p.first << ", " << p.second;
  size_t total = 0;
  for (const PixelWindow& w : out) total += static_cast<size_t>(w.width) * w.height;
  EXPECT_EQ(total, covered.size());  // no pixel in two windows
  EXPECT_EQ(out.size(), 3u);         // the chain is one; touching is not overlapping
}

TEST(TagWindows, EachTagInViewLiesInAWindowWithTheMargin) {
  const scenes::Scenario s =
      scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"), {"render.region=tags"});
  const EmbreeFrameRenderer r(s, 2);
  const FrameSetup& setup = r.setup();
  const double margin = setup.tag_window_options().MarginPx();
  const int ax = setup.tag_window_options().AlignXPx();
  EXPECT_EQ(ax % 16, 0);
  int checked = 0;
  for (int k = 0; k < scenes::FrameCount(s); k += 3) {
    const geometry::Rigid3d pose = setup.FramePose(k);
    const std::vector<PixelWindow> windows = setup.Windows({pose}, {scenes::FrameTime(s, k)});
    for (const PixelWindow& w : windows) {
      EXPECT_EQ(w.x0 % ax, 0);
      EXPECT_TRUE(w.x0 + w.width == 640 || (w.x0 + w.width) % ax == 0);
      EXPECT_EQ(w.Check(640, 480), "");
    }
    for (const TagInstance& tag : setup.mesh().tags) {
      const TagProjection p = ProjectTag(setup.camera_model(), pose, tag);
      for (const ProjectedPoint& c : p.corners) {
        if (!c.in_image) continue;
        // The quad's corner, `margin` px around it clipped to the image,
        // inside one window.
        bool inside = false;
        for (const PixelWindow& w : windows) {
          const double lo_x = std::max(-0.5, c.px.x() - margin),
                       hi_x = std::min(639.5, c.px.x() + margin);
          const double lo_y = std::max(-0.5, c.px.y() - margin),
                       hi_y = std::min(479.5, c.px.y() + margin);
          inside = inside || (lo_x >= w.x0 - 0.5 && hi_x <= w.x0 + w.width - 0.5 &&
                              lo_y >= w.y0 - 0.5 && hi_y <= w.y0 + w.height - 0.5);
        }
        EXPECT_TRUE(inside) << "frame " << k << " tag " << tag.index;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(TagWindows, AFrameWithNoTagInViewTracesNothing) {
  const scenes::Scenario s =
      scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"), {"render.region=tags"});
  const EmbreeFrameRenderer r(s, 2);
  // Looking the other way (up and back, at the sky): the first frame's camera
  // turned by 180 deg about its image-vertical axis, R diag(-1, 1, -1).
  geometry::Rigid3d pose = r.setup().FramePose(0);
  pose.rotation.col(0) *= -1.0;
  pose.rotation.col(2) *= -1.0;
  const RenderedFrame f = r.RenderAt(pose, 0);
  for (const TagInstance& tag : r.mesh().tags) {
    EXPECT_FALSE(ProjectTag(r.camera_model(), pose, tag).centre.in_front);
  }
  EXPECT_TRUE(f.windows.empty());
  EXPECT_TRUE(f.films.empty());
  ASSERT_EQ(f.image.pixels.size(), 640u * 480u);
  for (const std::uint8_t p : f.image.pixels) ASSERT_EQ(p, kTagWindowBackground);
}

TEST(TagWindows, TheComposedImageShowsTheWindowsOnABorderedBackground) {
  const scenes::Scenario s =
      scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"), {"render.region=tags"});
  const EmbreeFrameRenderer r(s, 2);
  const RenderedFrame f = r.Render(60);
  ASSERT_FALSE(f.windows.empty());
  const auto inside = Pixels(f.windows);
  const auto near = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (inside.count({x + dx, y + dy})) return true;
      }
    }
    return false;
  };
  int border = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      if (inside.count({x, y})) continue;
      const std::uint8_t p = f.image.pixels[static_cast<size_t>(y) * 640 + x];
      EXPECT_EQ(p, near(x, y) ? kTagWindowBorder : kTagWindowBackground) << x << ", " << y;
      border += near(x, y);
    }
  }
  EXPECT_GT(border, 0);
  // The whole film puts the windows' films back in place: depth and tag
  // where traced, nothing elsewhere.
  const Film whole = WholeFilm(f);
  const PixelWindow& w = f.windows[0];
  EXPECT_EQ(whole.Depth(w.x0 + 3, w.y0 + 2), f.films[0].Depth(3, 2));
  EXPECT_EQ(whole.Tag(0, 0), -1);
}

TEST(TagWindows, TheOsmesaBackendRefusesTheModeNamingTheFix) {
  const scenes::Scenario s = scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"),
                                                  {"render.region=tags", "renderer=osmesa"});
  try {
    OsmesaFrameRenderer r(s, 1);
    FAIL() << "no error";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("render.region: tags is not supported by renderer: "
                                         "osmesa"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("overflight_tags.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace geoloc::renderer
