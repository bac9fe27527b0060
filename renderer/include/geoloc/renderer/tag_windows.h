#pragma once
// Tag windows (render.region: tags; docs/renderer.md, "Tag windows"): the
// rectangles of a frame that the rendered mode needs traced, around each
// tag's projected print, with the margin that makes every pixel the
// detector's decision depends on the same as in the whole frame. Both
// backends trace only these pixels (FrameSetup::Windows); the detector runs
// on each; an image output shows them on a flat, bordered background.
#include <cstdint>
#include <string>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::renderer {

// The margin and grid of the windows. The derivation is in docs/renderer.md.
struct TagWindowOptions {
  // How far a pixel's value reaches for geometry: the box pixel filter of the
  // strata (half a pixel) and the texture footprint filter (up to about one
  // pixel more), pixels.
  double filter_margin_px = 1.5;
  // The detector (scenario `detector:`): quad finding on an image decimated
  // by quad_decimate, blurred by quad_sigma (decimated pixels), thresholded
  // in tiles of 4 x 4 decimated pixels, each pixel against the extremes of
  // the 3 x 3 tiles around its own; edges refined over quad_decimate + 1 px.
  double quad_decimate = 1.0;  // >= 1, unitless
  double quad_sigma_px = 0.0;  // >= 0, decimated pixels
  int edge_points =
      16;  // points projected along each print edge (>= 2): lens distortion bows edges
  // Beyond the image's undistorted bounds that a print is clipped to before
  // projection (so the lens model is only evaluated where it is valid), as a
  // fraction of the bounds' size, unitless.
  double clip_slack = 0.05;

  std::string Check() const;  // empty when valid
  // Pixels added on every side of a print's projected bounds.
  double MarginPx() const;
  // Window corners lie on multiples of this (relative to the rendered
  // area's origin): AprilTag's threshold tiles (4 x the decimation block) and,
  // in x, Embree's 16-pixel ray packets see the same pixels as in the whole
  // frame. Columns, rows.
  int AlignXPx() const;
  int AlignYPx() const;
};

// The scenario's detector settings as window options.
TagWindowOptions TagWindowOptionsFor(const scenes::Scenario& scenario);

// The undistorted normalised bounds (x_min, y_min, x_max, y_max) of `area`
// of the image: its border's pixels through the camera model. Computed once
// per camera.
struct NormalizedBounds {
  double x_min = 0.0, y_min = 0.0, x_max = 0.0, y_max = 0.0;
};
NormalizedBounds ImageNormalizedBounds(const scenes::CameraModel& model, const PixelWindow& area);

// The windows of one frame inside `area` (full-image pixels): for each tag,
// the pixel bounds of its printed square (the quad and its white border) at
// every sample pose (motion blur), clipped in front of the camera and to the
// image's normalised bounds, its edges projected at `edge_points` points,
// widened by MarginPx(), snapped outwards to the grid and clipped to `area`;
// overlapping windows merged. Empty when no print reaches the area.
std::vector<PixelWindow> TagWindows(const scenes::CameraModel& model,
                                    const NormalizedBounds& bounds, const PixelWindow& area,
                                    const std::vector<geometry::Rigid3d>& sample_poses,
                                    const std::vector<TagInstance>& tags,
                                    const TagWindowOptions& options);
// The same with the tags where they are at each sample's time (moving
// tags, SceneMesh::TagsAt): sample_tags holds one tag list per sample pose,
// or one list for all; every list the same tags in the same order.
std::vector<PixelWindow> TagWindows(const scenes::CameraModel& model,
                                    const NormalizedBounds& bounds, const PixelWindow& area,
                                    const std::vector<geometry::Rigid3d>& sample_poses,
                                    const std::vector<std::vector<TagInstance>>& sample_tags,
                                    const TagWindowOptions& options);

// Rectangles that overlap, merged into their bounding rectangle until none
// overlaps; sorted by (y0, x0).
std::vector<PixelWindow> MergeOverlapping(std::vector<PixelWindow> windows);

// What an image output shows outside the windows: a flat background and a
// one-pixel border just outside each window (on background pixels only).
constexpr std::uint8_t kTagWindowBackground = 64;  // grey level, 8 bits
constexpr std::uint8_t kTagWindowBorder = 255;     // grey level, 8 bits

// The whole image (`area`, channels) from the windows' developed images,
// the rest the background and the borders.
ImageU8 ComposeWindows(const PixelWindow& area, int channels,
                       const std::vector<PixelWindow>& windows, const std::vector<ImageU8>& images);

}  // namespace geoloc::renderer
