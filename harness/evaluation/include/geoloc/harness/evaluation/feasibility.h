#pragma once
// Can a scenario work, before anything is flown or rendered? For the GOI,
// the target and every tag: the frames it is in view, its size in pixels at
// the closest and farthest of them (f x size / range), whether the detector can resolve that
// size; the stereo pairs the paper's pair selection finds over the baseline
// (eqs (10), (12)); and warnings, each saying what to change, for geometry
// that cannot work (a camera looking away, the GOI never in view, tags too
// small, the shot frame without the target). `geoloc scenario check` prints
// it; `geoloc run` words its failures the same way (evaluation.cpp).
//
// Everything is computed from the truth flight and the one camera model
// (scenes::CameraModel, scenes::TruthNavFromCamera): no noise, no image.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain.h"
#include "geoloc/scenes/terrain_line_of_sight.h"

namespace geoloc::harness {

struct FeasibilityOptions {
  // Pixels per tag cell below which the detector no longer decodes a tag.
  // AprilTag samples each cell of the code; about 3 px a cell (24 px across
  // the 8 cells of a tag36h11 border square) is where detections start to
  // fail in `geoloc check` (docs/renderer.md). Pixels per cell, > 0.
  double min_px_per_cell = 3.0;
  // Below this the code cannot be sampled at all, and a frame gives no
  // measurement: a fatal warning when the GOI or the target has too few.
  // Between the floor and the guide a tag may or may not be detected (the
  // bundled loiter's 1.5 m tag36h11 tags at 86 m are 21 px, 2.6 px a cell,
  // and detected in every frame): a warning only. Pixels per cell, in
  // (0, min_px_per_cell].
  double floor_px_per_cell = 1.5;
  // Bearings of the GOI the calibration needs: eq (9) needs two and the
  // altitude a stereo pair (eqs (10)-(14)). Frames, >= 2.
  int min_goi_frames = 2;
  std::string Check() const;  // empty when valid
};

// Cells across the black border square (the quad the detector finds) of an
// AprilTag family the library ships (tag36h11: 8); 0 for an unknown name.
// The renderer's AprilTagFamily::width_at_border() is the reference
// (tests/renderer/ checks the two agree).
int TagBorderCells(const std::string& family);

// One object's view over the flight. A point (the GOI or the target of a
// synthetic scenario) has no size; a tag's size is the shortest edge of its
// border square seen face-on at its range, f x size_m / range_m (f the
// mean of fx_px and fy_px), pixels.
struct ObjectFeasibility {
  std::string name;  // "goi", "target", "world.tags[2]"
  bool is_tag = false;
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // NED metres
  std::string family;                                  // tags only
  int id = 0;                                          // tags only
  double size_m = 0.0;                                 // tags only: border square edge, metres
  int frames_in_view = 0;  // the centre projects inside the image, the terrain not in the way
  // Frames where the centre projects inside the image but the terrain hides
  // it (scenes/terrain_line_of_sight.h); not counted in frames_in_view.
  // Tags always; the GOI and the target in the rendered mode only (the
  // synthetic source measures a point whenever it projects).
  int frames_hidden = 0;
  int first_hidden_frame = -1;                   // -1: none
  scenes::TerrainObstruction first_obstruction;  // at first_hidden_frame
  int first_frame = -1;                          // first and last frame in view (-1: none)
  int last_frame = -1;
  int closest_frame = -1;   // the in-view frame nearest the camera (-1: none)
  int farthest_frame = -1;  // the in-view frame farthest from it
  double closest_range_m = 0.0;
  double farthest_range_m = 0.0;
  double closest_size_px = 0.0;   // tags: at closest_frame
  double farthest_size_px = 0.0;  // tags: at farthest_frame
  double min_size_px = 0.0;       // tags: the guide, min_px_per_cell x border cells
  double floor_size_px = 0.0;     // tags: the floor, floor_px_per_cell x border cells
  // Frames that give a measurement: for a tag, in view with its four corners
  // in the image and at least floor_size_px; for a point, frames_in_view.
  int frames_usable = 0;
};

// A rate-limited gimbal (camera.gimbal.max_rate_deg_s > 0) lags its
// command: the angle between the true and the commanded optical axes per
// frame, against half the field of view (the narrower of the two, about
// the principal point): beyond it, what the gimbal aims at may be out of
// the image.
struct GimbalLag {
  double max_rate_deg_s = 0.0;  // camera.gimbal.max_rate_deg_s
  double half_fov_deg = 0.0;    // atan of half the width over fx or height over fy, the smaller
  double max_lag_deg = 0.0;     // the largest lag over the frames, degrees
  int max_lag_frame = -1;
  int frames_over = 0;  // frames whose lag exceeds half_fov_deg
  int first_over = -1;  // the first and last of them (-1: none)
  int last_over = -1;
};

struct FeasibilityWarning {
  bool fatal = false;   // the scenario cannot work as it is
  std::string subject;  // "goi", "target", "world.tags[2]", "flight"
  std::string message;  // what is wrong and what to change
};

struct FeasibilityReport {
  bool rendered = false;  // judged for the rendered mode (tags detected) or synthetic
  int frame_count = 0;
  double duration_s = 0.0;
  int shot_frame = 0;  // the frame target.shot_time_s snaps to (the nearest)
  double shot_frame_time_s = 0.0;
  ObjectFeasibility goi;
  ObjectFeasibility target;
  // scenario.other_targets, in order ("targets[0] shed"); a moving one at its
  // position at each frame, as the target (and each target's tag) is.
  std::vector<ObjectFeasibility> other_targets;
  std::vector<ObjectFeasibility> tags;  // world.tags, in order
  // The GOI's bearings: its frames_usable, or in rendered mode those of its
  // tag (world.tags with role goi).
  int goi_bearings = 0;
  bool target_at_shot = false;  // the target gives a measurement at the shot frame
  // The paper's stereo pairs over the GOI's noise-free bearings: eq (10)
  // (overflight, D_pt) or eq (12) (loiter, S_pt), by the estimator itself.
  int stereo_pairs = 0;
  double baseline_threshold_m = 0.0;
  std::string stereo_message;           // the estimator's message when there is none
  std::optional<GimbalLag> gimbal_lag;  // a rate-limited gimbal only
  std::vector<FeasibilityWarning> warnings;
  bool Feasible() const;  // no fatal warning
};

// `rendered`: judge the tags the detector must find (a scenario with a
// world, in the rendered mode); otherwise the GOI and target are points that
// are measured whenever they are in view. A frame where the scenario's
// terrain (harness/terrain_model.h: ScenarioTerrain) stands between the
// camera and an object's centre hides it (ObjectFeasibility::frames_hidden). Throws
// scenes::InputError when `options.Check()` fails; `scenario` must pass Scenario::Check().
FeasibilityReport AnalyzeFeasibility(const scenes::Scenario& scenario, bool rendered,
                                     const FeasibilityOptions& options = {});
// The same with the terrain given: `terrain` (tag pads pressed, as
// ScenarioTerrain returns it, which the overload above reads) hides what it
// stands in front of; null hides nothing.
FeasibilityReport AnalyzeFeasibility(const scenes::Scenario& scenario, bool rendered,
                                     const FeasibilityOptions& options,
                                     const scenes::Terrain* terrain);

// "0.4 m tag is 9 px at its closest, below ~24 px for tag36h11" for a tag
// never large enough ("" otherwise): the words of `scenario check` and of
// `geoloc run`'s failures.
std::string TagSizeNote(const ObjectFeasibility& tag);

// The report as text: the frames, one row per object, the stereo pairs and
// the warnings.
std::string FormatFeasibility(const FeasibilityReport& report);

}  // namespace geoloc::harness
