// The rendered mode on moving targets (scenes/tags/targets_tags.yaml)
// against the synthetic mode it validates, over the same runs (seed and
// run index: the same navigation noise, common random numbers):
// - every frame in which the noise-free synthetic mode sees the moving truck
//   or the moving van, the rendered mode detects its tag, but where the
//   tag's quad is at the image border, within 0.3 px of the moved tag's
//   analytic centre, which is where the synthetic mode projects the target;
// - the truck's per-frame fixes by the usual approach (raw navigation and
//   the pixel, no calibration) agree between the modes to centimetres,
//   frame by frame: a tag drawn at its start would put them metres apart;
// - the truck's per-frame paper fixes, each scored against where the truck
//   is at that frame, have the same rms error in both modes (to 10 %) when
//   the synthetic pixel noise is the rendered detection error (the
//   approach of rendered_agreement_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

std::string Source(const std::string& rel) { return std::string(GEOLOC_SOURCE_DIR) + "/" + rel; }

// Whether the sighting's quad (its analytic corners) lies within `margin_px`
// of the image's edge or beyond it.
bool AtBorder(const PointSighting& s, const scenes::CameraIntrinsics& k, double margin_px) {
  if (!s.truth_corners) return true;
  for (const Eigen::Vector2d& c : s.truth_corners_px) {
    if (c.x() < margin_px - 0.5 || c.y() < margin_px - 0.5 ||
        c.x() > k.width_px - 0.5 - margin_px || c.y() > k.height_px - 0.5 - margin_px) {
      return true;
    }
  }
  return false;
}

const TargetFrameFix* Fix(const TargetFrameResult& f, const std::string& method) {
  for (const TargetFrameFix& x : f.fixes) {
    if (x.method == method && x.ok) return &x;
  }
  return nullptr;
}

struct ScoredRun {
  Observations obs;
  RunResult result;
};

ScoredRun Score(const scenes::Scenario& s, ObservationSource& source, std::uint64_t run) {
  ScoredRun r;
  r.obs = CollectObservations(s, source);
  r.result = EstimateAndScore(s, r.obs, run);
  ScoreTargets(s, r.obs, r.result);
  return r;
}

TEST(RenderedMovingTargets, RenderedModeSeesTheMovingTargetsWhereTheSyntheticModeDoes) {
  const std::string path = Source("scenes/tags/targets_tags.yaml");
  // Tag windows only (what `geoloc montecarlo` renders by default): the
  // same detections as whole frames at a fraction of the cost. Both modes'
  // estimators assume the same pixel sigma, the scenario's.
  const std::vector<std::string> common = {"estimator.noise_model.sigma_px=1"};
  std::vector<std::string> rendered_sets = common;
  rendered_sets.push_back("render.region=tags");
  const scenes::Scenario rendered_s = scenes::LoadScenario(path, rendered_sets);
  const scenes::CameraIntrinsics& k = rendered_s.camera.intrinsics;
  constexpr double kBorderPx = 6.0;  // a quad this near the edge may be cut by the detector
  const int runs = 3;

  std::vector<ScoredRun> rendered;
  double det2 = 0.0;
  int det_axes = 0;
  for (int run = 0; run < runs; ++run) {
    RenderedSourceOptions options = RenderedSourceOptionsFor(rendered_s, 2);
    RenderedObservationSource source(rendered_s, 1, static_cast<std::uint64_t>(run), options);
    rendered.push_back(Score(rendered_s, source, static_cast<std::uint64_t>(run)));
    for (const FrameObservation& f : rendered.back().obs.frames) {
      std::vector<const PointSighting*> all = {&f.goi, &f.target};
      for (const PointSighting& o : f.other_targets) all.push_back(&o);
      for (const PointSighting* s : all) {
        if (!s->detected || !s->in_view) continue;
        det2 += (s->measured_px - s->truth_px).squaredNorm();
        det_axes += 2;
      }
    }
  }
  const double sigma_px = std::sqrt(det2 / det_axes);  // per axis
  ASSERT_GT(sigma_px, 0.0);

  // Coverage and the usual fixes against the noise-free synthetic mode.
  std::vector<std::string> noise_free_sets = common;
  noise_free_sets.push_back("sensors.sigma_px=0");
  const scenes::Scenario noise_free = scenes::LoadScenario(path, noise_free_sets);
  double usual2 = 0.0, usual_worst = 0.0;
  int usual_fixes = 0;
  for (int run = 0; run < runs; ++run) {
    SyntheticObservationSource source(noise_free, 1, static_cast<std::uint64_t>(run));
    const ScoredRun a = Score(noise_free, source, static_cast<std::uint64_t>(run));
    const ScoredRun& b = rendered[run];
    ASSERT_EQ(a.obs.frames.size(), b.obs.frames.size());
    int truck_seen = 0, truck_found = 0, van_seen = 0, van_found = 0;
    for (size_t f = 0; f < a.obs.frames.size(); ++f) {
      const FrameObservation& fa = a.obs.frames[f];
      const FrameObservation& fb = b.obs.frames[f];
      ASSERT_EQ(fb.other_targets.size(), 2u);
      for (const auto& [sa, sb, seen, found, name] :
           {std::tuple<const PointSighting*, const PointSighting*, int*, int*, const char*>{
                &fa.target, &fb.target, &truck_seen, &truck_found, "truck"},
            {&fa.other_targets[1], &fb.other_targets[1], &van_seen, &van_found, "van"}}) {
        if (!sa->detected) continue;
        ++*seen;
        *found += sb->detected;
        if (!AtBorder(*sb, k, kBorderPx)) {
          EXPECT_TRUE(sb->detected)
              << name << " run " << run << " frame " << f << ": " << sb->failure;
        }
        if (sb->detected) {
          // The moved tag's analytic centre is where the synthetic mode
          // projects the target (but for the tag's lift, kTagLiftM = 1 mm:
          // 0.02 px here).
          EXPECT_LT((sb->measured_px - sb->truth_px).norm(), 0.3) << name << " frame " << f;
          EXPECT_LT((sb->truth_px - sa->truth_px).norm(), 0.05) << name << " frame " << f;
        }
      }
    }
    std::printf(
        "run %d: the synthetic mode sees the truck in %d frames, the rendered mode "
        "detects it in %d; the van %d, %d\n",
        run, truck_seen, truck_found, van_seen, van_found);
    EXPECT_GT(truck_found, 20);
    EXPECT_GT(van_found, 20);

    std::map<int, const TargetFrameResult*> by_frame;
    for (const TargetFrameResult& f : a.result.targets.at(0).frames) by_frame[f.frame] = &f;
    double moved = 0.0;
    for (const TargetFrameResult& f : b.result.targets.at(0).frames) {
      const auto it = by_frame.find(f.frame);
      if (it == by_frame.end()) continue;
      EXPECT_EQ(f.truth_in_nav, it->second->truth_in_nav);
      const TargetFrameFix* ua = Fix(*it->second, "usual");
      const TargetFrameFix* ub = Fix(f, "usual");
      ASSERT_TRUE(ua && ub) << "frame " << f.frame;
      const double d = (ub->p_in_nav - ua->p_in_nav).head<2>().norm();
      usual2 += d * d;
      usual_worst = std::max(usual_worst, d);
      ++usual_fixes;
      moved = std::max(moved, (f.truth_in_nav - rendered_s.target.p_in_nav).norm());
    }
    EXPECT_GT(moved, 5.0);  // the frames compared span metres of the track
  }
  const double usual_rms = std::sqrt(usual2 / std::max(usual_fixes, 1));
  std::printf(
      "truck usual fixes, rendered vs noise-free synthetic: %d frames, %.4f m rms, %.4f "
      "m max apart\n",
      usual_fixes, usual_rms, usual_worst);
  EXPECT_GT(usual_fixes, 60);
  EXPECT_LT(usual_rms, 0.02);
  EXPECT_LT(usual_worst, 0.06);

  // The paper fixes' rms error, the synthetic pixel noise at the rendered
  // detection error.
  std::vector<std::string> matched_sets = common;
  matched_sets.push_back("sensors.sigma_px=" + std::to_string(sigma_px));
  const scenes::Scenario matched = scenes::LoadScenario(path, matched_sets);
  double paper_a2 = 0.0, paper_b2 = 0.0;
  int paper_a = 0, paper_b = 0;
  for (int run = 0; run < runs; ++run) {
    SyntheticObservationSource source(matched, 1, static_cast<std::uint64_t>(run));
    const ScoredRun a = Score(matched, source, static_cast<std::uint64_t>(run));
    for (const TargetFrameResult& f : a.result.targets.at(0).frames) {
      if (const TargetFrameFix* x = Fix(f, "paper")) {
        paper_a2 += x->error_ned_m.head<2>().squaredNorm();
        ++paper_a;
      }
    }
    for (const TargetFrameResult& f : rendered[run].result.targets.at(0).frames) {
      if (const TargetFrameFix* x = Fix(f, "paper")) {
        paper_b2 += x->error_ned_m.head<2>().squaredNorm();
        ++paper_b;
      }
    }
  }
  ASSERT_GT(paper_a, 60);
  ASSERT_GT(paper_b, 60);
  const double rms_a = std::sqrt(paper_a2 / paper_a), rms_b = std::sqrt(paper_b2 / paper_b);
  std::printf(
      "truck paper fixes: detection %.4f px per axis; horizontal rms error rendered "
      "%.3f m (%d fixes), synthetic %.3f m (%d): ratio %.3f\n",
      sigma_px, rms_b, paper_b, rms_a, paper_a, rms_b / rms_a);
  EXPECT_GT(rms_b / rms_a, 0.9);
  EXPECT_LT(rms_b / rms_a, 1.1);
}

}  // namespace
}  // namespace geoloc::harness
