#pragma once
// A scenario's camera frames, rendered at the truth poses (not the measured
// ones): frame k at t = k / camera.frame_rate_hz, from k = 0 to the end of
// the flight, with R_nav_from_camera = C_b^n(truth attitude) *
// R_body_from_camera(mount, depression) (estimator/rotation.h), as the
// synthetic mode projects.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/embree_device.h"
#include "geoloc/renderer/film.h"
#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/renderer/integrator.h"
#include "geoloc/renderer/renderer.h"
#include "geoloc/renderer/sensor.h"
#include "geoloc/renderer/world.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::renderer {

// Frames of the flight: k = 0 .. FrameCount - 1.
int FrameCount(const scenes::Scenario& scenario);
double FrameTime(const scenes::Scenario& scenario, int frame);

// The truth camera pose at time t.
CameraPose TruthCameraPose(const scenes::Scenario& scenario, double time_s);
// One pose per sample: all the frame's pose, or with motion blur spread over
// [t - T/2, t + T/2] (T = exposure_time_s), sample s at time slot
// (s * m) mod spp (m coprime to spp, so time and stratum decorrelate).
std::vector<CameraPose> SamplePoses(const scenes::Scenario& scenario, int frame);

// A tag's analytic image position: its centre and corners (AprilTag's
// detection order) through the camera model, distortion included.
struct ProjectedPoint {
  bool in_front = false;                         // z > 0 in the camera frame
  bool in_image = false;                         // in front and inside the image
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // OpenCV pixel convention (valid if in_front)
};
struct TagProjection {
  ProjectedPoint centre;
  std::array<ProjectedPoint, 4> corners;
  bool in_view = false;  // the centre and all four corners in the image
};
TagProjection ProjectTag(const scenes::CameraModel& camera, const CameraPose& pose,
                         const TagInstance& tag);

SunSkyOptions SunSkyOptionsFor(const scenes::RenderSpec& render);
SensorOptions SensorOptionsFor(const scenes::RenderSpec& render);

// Everything to render one scenario: the Embree device, the world, the
// camera's ray tables, the integrator. Throws WorldError / ScenarioError
// style messages (naming the file and field) for bad input.
class ScenarioRenderer final : public FrameRenderer {
 public:
  // `threads` 0 = all cores. `window` renders part of the image. Runs
  // Scenario::Check() first.
  explicit ScenarioRenderer(const scenes::Scenario& scenario, int threads = 0,
                            PixelWindow window = {});

  const scenes::Scenario& scenario() const { return scenario_; }
  const World& world() const override { return *world_; }
  const scenes::CameraModel& camera_model() const override { return model_; }
  const TabulatedCamera& camera() const { return *camera_; }
  const Renderer& renderer() const { return *renderer_; }
  const SunSkyIntegrator& integrator() const { return *integrator_; }

  RenderedFrame Render(int frame) const override;
  // The same at a given pose (no motion blur); `frame` seeds the noise.
  RenderedFrame RenderAt(const CameraPose& pose, int frame) const override;

  // The frame's sidecar: pose, intrinsics, each tag's analytic pixels and
  // whether it is in view (docs/renderer.md). `files` maps a role
  // ("image", "depth", "mask") to a file name.
  nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const override;

 private:
  scenes::Scenario scenario_;
  int threads_;
  scenes::CameraModel model_;
  EmbreeDevice device_;
  std::unique_ptr<World> world_;
  std::unique_ptr<TabulatedCamera> camera_;
  std::unique_ptr<SunSkyIntegrator> integrator_;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace geoloc::renderer
