#include "geoloc/harness/imaging/rendered_source.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

std::string Source(const std::string& rel) { return std::string(GEOLOC_SOURCE_DIR) + "/" + rel; }

// `geoloc render` (scenes::FrameCount and the backends' frames) and `geoloc
// run` in both modes (the observation sources) fly the same frames at the
// same times. Before the frame model was shared the renderer counted
// floor(duration / period) and the synthetic source floor(duration * rate):
// at 10 Hz and 137.943999999656 m at 3.44 m/s (40.1 s less 3e-11 s) they
// gave 401 and 402 frames.
TEST(RenderedSource, FramesAndTimesAreTheSyntheticSourcesAndTheRenderersOwn) {
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
    int expect_frames = 0;  // 0: not checked
  };
  const std::vector<std::string> small = {"camera.width_px=160", "camera.height_px=120"};
  std::vector<Case> cases = {
      {"scenes/tags/overflight_tags.yaml", small, 0},
      {"scenes/tags/loiter_tags.yaml", small, 0},
      {"scenes/tags/overflight_tags.yaml", small, 0},
  };
  cases[2].sets.insert(cases[2].sets.end(),
                       {"camera.frame_rate_hz=10", "flight.line.length_m=137.943999999656"});
  cases[2].expect_frames = 402;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scenario + (c.expect_frames ? " (10 Hz, 40.1 s)" : ""));
    const scenes::Scenario s = scenes::LoadScenario(Source(c.scenario), c.sets);
    SyntheticObservationSource synthetic(s, 1, 0);
    RenderedSourceOptions options;
    options.render_threads = 2;
    options.prefetch = false;
    RenderedObservationSource rendered(s, 1, 0, options);
    const auto backend = renderer::MakeFrameRenderer(s, 2);
    ASSERT_EQ(synthetic.frame_count(), scenes::FrameCount(s));
    ASSERT_EQ(rendered.frame_count(), scenes::FrameCount(s));
    if (c.expect_frames) {
      EXPECT_EQ(scenes::FrameCount(s), c.expect_frames);
    }
    for (const int k : {0, 1, scenes::FrameCount(s) - 1}) {
      const double t = synthetic.Observe(k).time_s;
      EXPECT_EQ(rendered.Observe(k).time_s, t) << "frame " << k;
      EXPECT_EQ(backend->Render(k).time_s, t) << "frame " << k;
    }
  }
  // The paper scenarios (no world) through the synthetic source alone.
  for (const char* paper : {"scenes/paper/overflight.yaml", "scenes/paper/loiter.yaml"}) {
    const scenes::Scenario s = scenes::LoadScenario(Source(paper));
    SyntheticObservationSource synthetic(s, 1, 0);
    EXPECT_EQ(synthetic.frame_count(), scenes::FrameCount(s)) << paper;
    EXPECT_EQ(synthetic.Observe(3).time_s, scenes::FrameTime(s, 3)) << paper;
  }
}

}  // namespace
}  // namespace geoloc::harness
