// The format readers of docs/scenario-format.md: the keys of each block, which
// are required and which go together. The defaults are the spec structs'
// (scenario.h); the reading, typing and error placing is checked_yaml.h's,
// and the checks of the values Scenario::Check's.
#include "geoloc/scenes/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "checked_yaml.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/scenario_keys.h"
#include "scenario_blocks.h"

namespace geoloc::scenes {
namespace {

using checked_yaml::Block;
using checked_yaml::Context;
using checked_yaml::Describe;
using checked_yaml::Join;

constexpr size_t kMaxTags = 1000;    // world.tags
constexpr size_t kMaxModels = 1000;  // world.models

std::string Num(double value) { return MessageNumber(value, 10); }

void ReadCamera(const Block& cam, CameraSpec* camera) {
  cam.Require("mount");
  ReadCameraMount(cam, camera);  // mount, azimuth_deg, roll_deg, gimbal
  cam.Double("depression_deg", &camera->depression_deg);
  cam.Double("frame_rate_hz", &camera->frame_rate_hz);
  int width = 0;
  int height = 0;
  cam.Require("width_px");
  cam.Int("width_px", &width);
  cam.Require("height_px");
  cam.Int("height_px", &height);

  const std::vector<std::string> explicit_keys = {"fx_px", "fy_px", "cx_px", "cy_px"};
  std::vector<std::string> present;
  std::vector<std::string> missing;
  for (const std::string& key : explicit_keys) {
    (cam.Has(key) ? present : missing).push_back(key);
  }
  const bool has_fov = cam.Has("fov_deg");
  if (has_fov && !present.empty()) {
    cam.Fail(present[0],
             "camera: give either fov_deg (with optional fov_axis) or all of fx_px, fy_px, cx_px, "
             "cy_px, not both (found fov_deg and " +
                 Join(present) + ")");
  }
  if (!has_fov && present.empty()) {
    cam.Fail("fov_deg",
             "camera: no focal length; give fov_deg (with optional fov_axis: horizontal | "
             "vertical) or all of fx_px, fy_px, cx_px, cy_px");
  }
  if (!has_fov && !missing.empty()) {
    cam.Fail(present[0], "camera: missing " + Join(missing) +
                             "; the explicit form needs all of fx_px, fy_px, cx_px, cy_px (or "
                             "give fov_deg instead)");
  }
  if (!has_fov && cam.Has("fov_axis")) {
    cam.Fail("fov_axis", "camera.fov_axis is only used with fov_deg; remove it");
  }

  if (has_fov) {
    double fov_deg = 0.0;
    cam.Double("fov_deg", &fov_deg);
    if (!(fov_deg > 0.0 && fov_deg < 180.0)) {
      cam.Fail("fov_deg", "camera.fov_deg must be in (0, 180) degrees (got " + Num(fov_deg) + ")");
    }
    bool horizontal = true;
    cam.Enum<bool>("fov_axis", {{"horizontal", true}, {"vertical", false}}, &horizontal);
    camera->intrinsics = CameraIntrinsics::FromFieldOfView(width, height, fov_deg, horizontal);
  } else {
    camera->intrinsics.width_px = width;
    camera->intrinsics.height_px = height;
    cam.Double("fx_px", &camera->intrinsics.fx_px);
    cam.Double("fy_px", &camera->intrinsics.fy_px);
    cam.Double("cx_px", &camera->intrinsics.cx_px);
    cam.Double("cy_px", &camera->intrinsics.cy_px);
  }

  if (cam.Has("distortion")) {
    const Block d = cam.Child("distortion", {"k1", "k2", "p1", "p2", "k3"});
    Distortion& out = camera->intrinsics.distortion;
    d.Double("k1", &out.k1);
    d.Double("k2", &out.k2);
    d.Double("p1", &out.p1);
    d.Double("p2", &out.p2);
    d.Double("k3", &out.k3);
  }
}

void ReadPoint(const Block& b, Eigen::Vector3d* p) { ReadNedPoint(b, p); }

void ReadWorld(const Block& w, WorldSpec* world) {
  if (w.Has("ground")) {
    const Block g = w.Child(
        "ground", {"kind", "texture", "texture_size_m", "down_m", "gltf", "albedo", "north_m",
                   "east_m", "slope_deg", "aspect_deg", "file", "resolution_m", "height_scale_m"});
    GroundSpec& out = world->ground;
    g.Enum<GroundKind>("kind",
                       {{"plane", GroundKind::kPlane},
                        {"tilted_plane", GroundKind::kTiltedPlane},
                        {"heightmap", GroundKind::kHeightmap},
                        {"gltf", GroundKind::kGltf}},
                       &out.kind);
    g.String("texture", &out.texture);
    g.Double("texture_size_m", &out.texture_size_m);
    g.Double("down_m", &out.down_m);
    g.String("gltf", &out.gltf);
    g.Double("albedo", &out.albedo);
    g.Double("north_m", &out.north_m);
    g.Double("east_m", &out.east_m);
    g.Double("slope_deg", &out.slope_deg);
    g.Double("aspect_deg", &out.aspect_deg);
    g.String("file", &out.file);
    g.Double("resolution_m", &out.resolution_m);
    g.Double("height_scale_m", &out.height_scale_m);
    // Each kind's keys (docs/scenario-format.md, "world.ground"); another
    // kind's key is a mistake, not something to ignore.
    struct KindKeys {
      GroundKind kind;
      const char* name;
      std::vector<std::string> keys;
    };
    const std::vector<std::string> surface = {"texture", "texture_size_m", "albedo", "down_m"};
    const KindKeys kinds[] = {
        {GroundKind::kPlane, "plane", {}},
        {GroundKind::kTiltedPlane,
         "tilted_plane",
         {"north_m", "east_m", "slope_deg", "aspect_deg"}},
        {GroundKind::kHeightmap,
         "heightmap",
         {"north_m", "east_m", "file", "resolution_m", "height_scale_m"}},
        {GroundKind::kGltf, "gltf", {"gltf"}},
    };
    for (const KindKeys& k : kinds) {
      if (k.kind != out.kind) continue;
      std::vector<std::string> used = k.keys;
      if (k.kind != GroundKind::kGltf) used.insert(used.end(), surface.begin(), surface.end());
      for (const char* key :
           {"texture", "texture_size_m", "down_m", "gltf", "albedo", "north_m", "east_m",
            "slope_deg", "aspect_deg", "file", "resolution_m", "height_scale_m"}) {
        if (g.Has(key) && std::find(used.begin(), used.end(), key) == used.end()) {
          g.Fail(key, std::string("world.ground.") + key + " is not used with kind: " + k.name +
                          " (docs/scenario-format.md, \"world.ground\"); remove it");
        }
      }
    }
    if (out.kind == GroundKind::kGltf) g.Require("gltf", " (world.ground.kind is gltf)");
    if (out.kind == GroundKind::kHeightmap) g.Require("file", " (world.ground.kind is heightmap)");
  }
  w.MaxItems("tags", kMaxTags);
  w.MaxItems("models", kMaxModels);
  for (const Block& t : w.Items("tags", {"family", "id", "size_m", "north_m", "east_m", "down_m",
                                         "yaw_deg", "role", "black_albedo", "white_albedo"})) {
    TagSpec tag;
    t.String("family", &tag.family);
    t.Require("id");
    t.Int("id", &tag.id);
    t.Require("size_m");
    t.Double("size_m", &tag.size_m);
    ReadPoint(t, &tag.p_in_nav);
    t.Double("yaw_deg", &tag.yaw_deg);
    t.Enum("role", TagRoleNames(), &tag.role);
    t.Double("black_albedo", &tag.black_albedo);
    t.Double("white_albedo", &tag.white_albedo);
    world->tags.push_back(tag);
  }
  for (const Block& m :
       w.Items("models", {"gltf", "north_m", "east_m", "down_m", "yaw_deg", "scale"})) {
    ModelSpec model;
    m.Require("gltf");
    m.String("gltf", &model.gltf);
    ReadPoint(m, &model.p_in_nav);
    m.Double("yaw_deg", &model.yaw_deg);
    m.Double("scale", &model.scale);
    world->models.push_back(model);
  }
}

void ReadRender(const Block& r, RenderSpec* render) {
  r.Int("spp", &render->spp);
  r.UInt64("seed", &render->seed);
  r.Double("exposure", &render->exposure);
  r.Double("gamma", &render->gamma);
  r.Double("sun_azimuth_deg", &render->sun_azimuth_deg);
  r.Double("sun_elevation_deg", &render->sun_elevation_deg);
  r.Double("sun_irradiance", &render->sun_irradiance);
  r.Double("sky_ambient", &render->sky_ambient);
  r.Bool("shadows", &render->shadows);
  if (r.Has("noise")) {
    const Block n = r.Child("noise", {"electrons_at_white", "read_noise_e"});
    n.Double("electrons_at_white", &render->noise.electrons_at_white);
    n.Double("read_noise_e", &render->noise.read_noise_e);
  }
  r.Double("exposure_time_s", &render->exposure_time_s);
  r.Bool("motion_blur", &render->motion_blur);
  r.Enum<RenderOutput>("output", {{"grey", RenderOutput::kGrey}, {"rgb", RenderOutput::kRgb}},
                       &render->output);
  r.Bool("depth_exr", &render->depth_exr);
  r.Bool("id_mask", &render->id_mask);
  r.Enum<RenderRegion>("region", {{"full", RenderRegion::kFull}, {"tags", RenderRegion::kTags}},
                       &render->region);
}

Scenario Read(const Context& ctx, const YAML::Node& root) {
  if (!root.IsMap()) {
    ctx.Fail("", root.Mark(),
             "expected a map of scenario keys at top level, got " + Describe(root));
  }
  const Block top(ctx, root, "", root.Mark(),
                  {"name", "maneuver", "geodetic_origin", "camera", "flight", "sensors", "goi",
                   "target", "targets", "estimator", "world", "render", "renderer", "detector"});
  Scenario s;
  top.String("name", &s.name);
  top.Require("maneuver");
  top.Enum("maneuver", ManeuverNames(), &s.maneuver);

  if (top.Has("geodetic_origin")) {
    const Block g = top.Child("geodetic_origin", {"latitude_deg", "longitude_deg", "height_m"});
    g.Double("latitude_deg", &s.geodetic_origin.latitude_deg);
    g.Double("longitude_deg", &s.geodetic_origin.longitude_deg);
    g.Double("height_m", &s.geodetic_origin.height_m);
  }

  top.Require("camera");
  std::vector<std::string> camera_keys = {
      "mount",    "depression_deg", "frame_rate_hz", "width_px", "height_px", "fov_deg",
      "fov_axis", "fx_px",          "fy_px",         "cx_px",    "cy_px",     "distortion"};
  camera_keys.insert(camera_keys.end(), CameraMountKeys().begin(), CameraMountKeys().end());
  ReadCamera(top.Child("camera", camera_keys), &s.camera);

  top.Require("flight");
  ReadFlightBlock(top.Child("flight", FlightKeys()),
                  top.Has("geodetic_origin") ? &s.geodetic_origin : nullptr, &s.flight);

  if (top.Has("sensors")) {
    const Block b =
        top.Child("sensors", {"gps_rate_hz", "sigma_horizontal_m", "sigma_baro_m", "yaw_bias_deg",
                              "sigma_yaw_deg", "sigma_pitch_deg", "sigma_roll_deg", "sigma_px"});
    b.Double("gps_rate_hz", &s.sensors.gps_rate_hz);
    b.Double("sigma_horizontal_m", &s.sensors.sigma_horizontal_m);
    b.Double("sigma_baro_m", &s.sensors.sigma_baro_m);
    b.Double("yaw_bias_deg", &s.sensors.yaw_bias_deg);
    b.Double("sigma_yaw_deg", &s.sensors.sigma_yaw_deg);
    b.Double("sigma_pitch_deg", &s.sensors.sigma_pitch_deg);
    b.Double("sigma_roll_deg", &s.sensors.sigma_roll_deg);
    b.Double("sigma_px", &s.sensors.sigma_px);
  }

  top.Require("goi");
  ReadPoint(top.Child("goi", {"north_m", "east_m", "down_m"}), &s.goi.p_in_nav);

  top.Require("target");
  const GeodeticOrigin* origin = top.Has("geodetic_origin") ? &s.geodetic_origin : nullptr;
  std::vector<std::string> primary_keys = TargetKeys();
  primary_keys.erase(std::find(primary_keys.begin(), primary_keys.end(), "role"));
  ReadTargetBlock(top.Child("target", primary_keys), origin, TargetRole::kPrimary, &s.target);
  if (top.Has("targets")) ReadTargetList(top, origin, &s.other_targets);

  if (top.Has("estimator"))
    ReadEstimatorBlock(top.Child("estimator", EstimatorKeys()), &s.estimator);

  if (top.Has("world")) {
    s.has_world = true;
    ReadWorld(top.Child("world", {"ground", "tags", "models"}), &s.world);
  }
  top.Enum<RendererBackend>(
      "renderer", {{"embree", RendererBackend::kEmbree}, {"osmesa", RendererBackend::kOsmesa}},
      &s.renderer);
  if (top.Has("detector")) ReadDetectorBlock(top.Child("detector", DetectorKeys()), &s.detector);
  if (top.Has("render")) {
    s.has_render = true;
    ReadRender(top.Child("render", {"spp", "seed", "exposure", "gamma", "sun_azimuth_deg",
                                    "sun_elevation_deg", "sun_irradiance", "sky_ambient", "shadows",
                                    "noise", "exposure_time_s", "motion_blur", "output",
                                    "depth_exr", "id_mask", "region"}),
               &s.render);
  }
  return s;
}

Scenario Load(const std::string& yaml_text, const std::string& source_name,
              const std::vector<std::string>& overrides,
              std::map<std::string, std::vector<std::string>>* keys_read = nullptr) {
  Context ctx(source_name);
  ctx.RecordKeysInto(keys_read);
  YAML::Node root = checked_yaml::ParseDocument(yaml_text, source_name);
  for (const std::string& text : overrides) {
    checked_yaml::ApplyOverride(text, &root, &ctx);
  }
  Scenario scenario;
  try {
    scenario = Read(ctx, root);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks types first
    throw ScenarioError(source_name + ": " + e.what());
  }
  const std::string problem = scenario.Check();
  if (!problem.empty()) {
    throw ScenarioError(source_name + ": " + problem);
  }
  return scenario;
}

}  // namespace

const std::vector<std::string>& EstimatorKeys() {
  static const std::vector<std::string> keys = {"linearization",
                                                "max_wls_iterations",
                                                "wls_step_tolerance_deg",
                                                "l1",
                                                "l2",
                                                "rectification",
                                                "fixed_point_tolerance_deg",
                                                "fixed_point_max_iterations",
                                                "initial_yaw_bias_deg",
                                                "terrain_height_error_m",
                                                "methods",
                                                "noise_model"};
  return keys;
}

const std::vector<std::string>& DetectorKeys() {
  static const std::vector<std::string> keys = {"quad_decimate",     "quad_sigma",  "refine_edges",
                                                "decode_sharpening", "max_hamming", "threads"};
  return keys;
}

void ReadNedPoint(const Block& b, Eigen::Vector3d* p) {
  b.Double("north_m", &p->x());
  b.Double("east_m", &p->y());
  b.Double("down_m", &p->z());
}

void ReadEstimatorBlock(const Block& b, EstimatorSpec* out) {
  EstimatorSpec& e = *out;
  b.Enum<WlsLinearization>(
      "linearization",
      {{"paper_single", WlsLinearization::kPaperSingle}, {"iterated", WlsLinearization::kIterated}},
      &e.linearization);
  b.Int("max_wls_iterations", &e.max_wls_iterations);
  b.Double("wls_step_tolerance_deg", &e.wls_step_tolerance_deg);
  b.Int("l1", &e.l1);
  b.Int("l2", &e.l2);
  b.Enum<OverflightRectification>(
      "rectification",
      {{"mount_only", OverflightRectification::kMountOnly},
       {"measured_attitude", OverflightRectification::kMeasuredAttitude}},
      &e.rectification);
  b.Double("fixed_point_tolerance_deg", &e.fixed_point_tolerance_deg);
  b.Int("fixed_point_max_iterations", &e.fixed_point_max_iterations);
  b.Double("initial_yaw_bias_deg", &e.initial_yaw_bias_deg);
  b.Double("terrain_height_error_m", &e.terrain_height_error_m);
  b.NameList("methods", EstimatorSpec::AllMethods(), &e.methods);
  if (b.Has("noise_model")) {
    const Block n = b.Child(
        "noise_model", {"sigma_horizontal_m", "sigma_baro_m", "sigma_yaw_deg", "sigma_pitch_deg",
                        "sigma_roll_deg", "sigma_px", "sigma_pan_deg", "sigma_tilt_deg"});
    const auto read = [&n](const std::string& key, std::optional<double>* value_out) {
      if (!n.Has(key)) return;
      double value = 0.0;
      n.Double(key, &value);
      *value_out = value;
    };
    read("sigma_horizontal_m", &e.noise_model.sigma_horizontal_m);
    read("sigma_baro_m", &e.noise_model.sigma_baro_m);
    read("sigma_yaw_deg", &e.noise_model.sigma_yaw_deg);
    read("sigma_pitch_deg", &e.noise_model.sigma_pitch_deg);
    read("sigma_roll_deg", &e.noise_model.sigma_roll_deg);
    read("sigma_px", &e.noise_model.sigma_px);
    read("sigma_pan_deg", &e.noise_model.sigma_pan_deg);
    read("sigma_tilt_deg", &e.noise_model.sigma_tilt_deg);
  }
}

void ReadDetectorBlock(const Block& d, DetectorSpec* out) {
  d.Double("quad_decimate", &out->quad_decimate);
  d.Double("quad_sigma", &out->quad_sigma);
  d.Bool("refine_edges", &out->refine_edges);
  d.Double("decode_sharpening", &out->decode_sharpening);
  d.Int("max_hamming", &out->max_hamming);
  d.Int("threads", &out->threads);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = ReadInputFile(path, kMaxScenarioBytes, "scenario file");
  } catch (const InputError& e) {
    throw ScenarioError(e.what());
  }
  Scenario scenario = Load(text, path, overrides);
  scenario.source_path = path;
  return scenario;
}

Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::vector<std::string>& overrides) {
  return Load(yaml_text, source_name, overrides);
}

std::string OverriddenScenarioText(const std::string& yaml_text, const std::string& source_name,
                                   const std::vector<std::string>& overrides) {
  Context ctx(source_name);
  YAML::Node root = checked_yaml::ParseDocument(yaml_text, source_name);
  for (const std::string& text : overrides) {
    checked_yaml::ApplyOverride(text, &root, &ctx);
  }
  YAML::Emitter out;
  out << root;
  if (!out.good())
    throw ScenarioError(source_name + ": cannot write the YAML back: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

std::map<std::string, std::vector<std::string>> ScenarioKeysRead(const std::string& yaml_text,
                                                                 const std::string& source_name) {
  std::map<std::string, std::vector<std::string>> keys;
  Load(yaml_text, source_name, {}, &keys);
  return keys;
}

}  // namespace geoloc::scenes
