#pragma once
// The interface every image backend of the rendered mode implements (the
// Embree ray tracer, scenario_renderer.h, and the OSMesa rasteriser,
// osmesa_renderer.h; docs/renderer.md): the frames of one scenario at the
// truth poses, the world they show, the one camera model they share, and
// the sidecar truth of a frame.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/film.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/renderer/world.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::renderer {

struct RenderedFrame {
  int frame = 0;
  double time_s = 0.0;
  CameraPose pose;  // at the frame time (mid-exposure)
  Film film;
  ImageU8 image;
  double render_ms = 0.0;   // tracing and shading
  double develop_ms = 0.0;  // sensor model
};

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Frame k at the truth pose (with motion blur when the scenario asks).
  virtual RenderedFrame Render(int frame) const = 0;
  // The same at a given pose (no motion blur); `frame` seeds the noise.
  virtual RenderedFrame RenderAt(const CameraPose& pose, int frame) const = 0;
  virtual const World& world() const = 0;
  virtual const scenes::CameraModel& camera_model() const = 0;
  // The frame's sidecar: pose, intrinsics, each tag's analytic pixels and
  // whether it is in view (docs/renderer.md). `files` maps a role
  // ("image", "depth", "mask") to a file name.
  virtual nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const = 0;
};

// The scenario's backend (`renderer: embree | osmesa`). Throws WorldError for
// a bad world and OsmesaError (naming the backend, suggesting the other)
// when no OSMesa context can be made.
std::unique_ptr<FrameRenderer> MakeFrameRenderer(const scenes::Scenario& scenario, int threads = 0);

}  // namespace geoloc::renderer
