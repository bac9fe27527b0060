#include "geoloc/harness/imaging/rendered_source.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "geoloc/harness/imaging/detection_match.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

std::string RenderedSourceOptions::Check() const {
  if (render_threads < 0) return "render threads must be >= 0 (0 = all cores)";
  if (max_hamming < 0) return "detector max_hamming must be >= 0";
  if (detectors < 1 || detectors > 64) return "detectors must be in [1, 64]";
  return detector.Check();
}

namespace {

scenes::Scenario PerRun(const scenes::Scenario& s, std::uint64_t seed, std::uint64_t run_index) {
  scenes::Scenario copy = s;
  // Image noise differs per run like every other noise; run 0 of seed 1 keeps
  // the scenario's own render.seed, so `geoloc render` and `geoloc run` agree.
  if (seed != 1 || run_index != 0) {
    copy.render.seed =
        s.render.seed ^ (seed * 0x9e3779b97f4a7c15ull) ^ (run_index + 1) * 0xbf58476d1ce4e5b9ull;
  }
  return copy;
}

int FindRole(const scenes::Scenario& s, scenes::TagRole role) {
  for (size_t i = 0; i < s.world.tags.size(); ++i) {
    if (s.world.tags[i].role == role) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

RenderedObservationSource::RenderedObservationSource(const scenes::Scenario& scenario,
                                                     std::uint64_t seed, std::uint64_t run_index)
    : RenderedObservationSource(scenario, seed, run_index, RenderedSourceOptionsFor(scenario, 0)) {}

RenderedObservationSource::RenderedObservationSource(const scenes::Scenario& scenario,
                                                     std::uint64_t seed, std::uint64_t run_index,
                                                     const RenderedSourceOptions& options)
    : scenario_(PerRun(scenario, seed, run_index)),
      options_(options),
      nav_(SimulateNavigation(scenes::Trajectory(scenario.flight), scenario.sensors, seed,
                              run_index)),
      seed_(seed),
      run_index_(run_index),
      frame_count_(scenes::FrameCount(scenario)),
      gimbal_track_(scenario) {
  const std::string where = scenario.source_path.empty() ? "scenario" : scenario.source_path;
  if (!scenario.has_world) {
    throw scenes::InputError(where +
                             ": the rendered mode needs a `world:` block with the GOI's and "
                             "the target's tags (docs/scenario-format.md); use --mode "
                             "synthetic for analytic projection");
  }
  goi_tag_ = FindRole(scenario_, scenes::TagRole::kGoi);
  target_tag_ = scenario_.TagOfTarget(0);
  if (goi_tag_ < 0 || target_tag_ < 0) {
    throw scenes::InputError(where +
                             ": world.tags needs one tag with role: goi and one with "
                             "role: target (the rendered mode detects them)");
  }
  // Every other target is seen through its own tag (Scenario::Check links
  // each tag_id to one role: target tag).
  for (std::size_t j = 0; j < scenario_.other_targets.size(); ++j) {
    const int tag = scenario_.TagOfTarget(j + 1);
    if (tag < 0) {
      throw scenes::InputError(where + ": " + scenario_.TargetKey(j + 1) + " (\"" +
                               scenario_.other_targets[j].name +
                               "\") has no world tag: give it tag_id and a world.tags item "
                               "with that id and role: target");
    }
    other_tags_.push_back(tag);
  }
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw scenes::InputError(where + ": " + bad);
  }
  options_.detector.families.clear();
  for (const scenes::TagSpec& t : scenario_.world.tags) {
    if (std::find(options_.detector.families.begin(), options_.detector.families.end(), t.family) ==
        options_.detector.families.end()) {
      options_.detector.families.push_back(t.family);
    }
  }
  renderer_ = renderer::MakeFrameRenderer(scenario_, options_.render_threads);
  detector_ = std::make_unique<AprilTagDetector>(options_.detector);
  last_frame_ = std::make_unique<renderer::RenderedFrame>();
}

RenderedObservationSource::~RenderedObservationSource() {
  pipeline_.reset();                      // joins its threads, which use the renderer
  if (pending_.valid()) pending_.wait();  // the renderer must outlive its work
}

PointSighting RenderedObservationSource::Sight(
    int tag_index, const std::vector<AprilTagDetection>& detections) const {
  // Where the tag is at the frame's time (a moving target's rides its
  // track): the placement both backends drew.
  const renderer::TagInstance tag = renderer_->mesh().tags[tag_index].At(last_frame_->time_s);
  const renderer::TagProjection p =
      renderer::ProjectTag(renderer_->camera_model(), last_frame_->nav_from_camera, tag);
  PointSighting s;
  s.in_view = p.centre.in_image;
  if (s.in_view) s.truth_px = p.centre.px;
  s.truth_corners = true;  // a corner behind the camera has no pixel
  for (int i = 0; i < 4; ++i) {
    s.truth_corners = s.truth_corners && p.corners[i].in_front;
    s.truth_corners_px[i] = p.corners[i].px;
  }
  if (MatchTagDetection(detections, tag.spec.family, tag.spec.id, options_.max_hamming, &s)) {
    return s;
  }
  if (!p.centre.in_image) {
    s.failure = "out_of_view";
  } else if (!p.in_view) {
    s.failure = "partly_out_of_view";
  } else {
    s.failure = "not_detected";
  }
  return s;
}

FrameObservation RenderedObservationSource::Observe(int k) {
  using Clock = std::chrono::steady_clock;
  FrameObservation f;
  f.frame_index = k;
  f.time_s = scenes::FrameTime(scenario_, k);
  f.truth = scenes::Trajectory(scenario_.flight).At(f.time_s);
  f.nav = nav_.At(f.time_s);
  if (scenario_.camera.mount == scenes::CameraMountKind::kGimbal) {
    // The renderer's pose is TruthNavFromCamera, through these true angles.
    f.gimbal_truth = gimbal_track_.At(f.truth);
    f.gimbal_reported =
        ReportedGimbalAngles(scenario_.camera.gimbal.report, *f.gimbal_truth, seed_, run_index_, k);
  }

  const auto t0 = Clock::now();
  std::vector<AprilTagDetection> detections;
  double detect_ms = 0.0;
  if (options_.detectors > 1) {
    // A frame other than the pipeline's next (frames skipped): start again there.
    if (!pipeline_ || pipeline_->next_index() != k) {
      pipeline_.reset();
      pipeline_ =
          std::make_unique<FramePipeline>([this](int frame) { return renderer_->Render(frame); },
                                          options_.detector, options_.detectors, k, frame_count_);
    }
    DetectedFrame done = pipeline_->Next();
    *last_frame_ = std::move(done.frame);
    detections = std::move(done.detections);
    detect_ms = done.detect_ms;
  } else {
    if (pending_index_ == k && pending_.valid()) {
      *last_frame_ = pending_.get();
    } else {
      if (pending_.valid()) pending_.wait();
      *last_frame_ = renderer_->Render(k);
    }
    pending_index_ = -1;
    if (options_.prefetch && k + 1 < frame_count_) {
      pending_ =
          std::async(std::launch::async, [this, next = k + 1] { return renderer_->Render(next); });
      pending_index_ = k + 1;
    }
  }
  const auto t1 = Clock::now();
  if (options_.detectors == 1) {
    detections = DetectInFrame(*detector_, *last_frame_);
    detect_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  }

  f.goi = Sight(goi_tag_, detections);
  f.target = Sight(target_tag_, detections);
  for (const int tag : other_tags_) f.other_targets.push_back(Sight(tag, detections));
  last_stats_ = {};
  last_stats_.render_ms = last_frame_->render_ms + last_frame_->develop_ms;
  last_stats_.wait_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  last_stats_.detect_ms = detect_ms;
  last_stats_.detections = static_cast<int>(detections.size());
  for (const AprilTagDetection& d : detections) {
    bool known = false;
    for (const renderer::TagInstance& t : renderer_->mesh().tags) {
      known = known || (t.spec.family == d.family && t.spec.id == d.id);
    }
    last_stats_.unknown_detections += !known;
  }
  last_detections_ = detections;
  return f;
}

}  // namespace geoloc::harness
