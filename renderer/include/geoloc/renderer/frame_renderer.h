#pragma once
// The interface every image backend of the rendered mode implements: the
// Embree ray tracer (embree_frame_renderer.h) and the OSMesa rasteriser
// (osmesa_frame_renderer.h), peers over one FrameSetup (frame_setup.h: the
// scenario, the camera model and rays, the scene mesh, the poses, the
// sidecar). docs/renderer.md.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/frame_setup.h"

namespace geoloc::renderer {

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // What the frames are made from.
  virtual const FrameSetup& setup() const = 0;
  // Frame k at the truth pose (with motion blur when the scenario asks).
  virtual RenderedFrame Render(int frame) const = 0;
  // The same at a given pose (no motion blur); `frame` seeds the noise.
  virtual RenderedFrame RenderAt(const geometry::Rigid3d& nav_from_camera, int frame) const = 0;
  // FrameSetup::Sidecar, with the backend's name where it is not the
  // default one.
  virtual nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const = 0;

  const SceneMesh& mesh() const { return setup().mesh(); }
  const scenes::CameraModel& camera_model() const { return setup().camera_model(); }
  const scenes::Scenario& scenario() const { return setup().scenario(); }
};

// The scenario's backend (`renderer: embree | osmesa`). Throws WorldError for
// a bad world and OsmesaError (naming the backend, suggesting the other)
// when no OSMesa context can be made.
std::unique_ptr<FrameRenderer> MakeFrameRenderer(const scenes::Scenario& scenario, int threads = 0);

}  // namespace geoloc::renderer
