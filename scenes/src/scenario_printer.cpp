#include "geoloc/scenes/scenario_printer.h"

#include <charconv>
#include <sstream>
#include <string>

#include "geoloc/scenes/enum_names.h"

namespace geoloc::scenes {
namespace {

// The shortest text that reads back to the same double (std::to_chars).
std::string Exact(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// YAML double-quoted string (names and paths are UTF-8 already).
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

class Writer {
 public:
  void Open(const std::string& key, const std::string& comment = "") {
    Line(key + ":", comment);
    indent_ += 2;
  }
  void Close() { indent_ -= 2; }
  void Item() { item_ = true; }
  void Value(const std::string& key, const std::string& value, const std::string& comment = "") {
    Line(key + ": " + value, comment);
  }
  void Number(const std::string& key, double value, const std::string& unit = "") {
    Value(key, Exact(value), unit);
  }
  void Integer(const std::string& key, long long value, const std::string& unit = "") {
    Value(key, std::to_string(value), unit);
  }
  void Bool(const std::string& key, bool value) { Value(key, value ? "true" : "false"); }
  void Comment(const std::string& text) { Line("", text); }
  std::string Text() const { return out_.str(); }

 private:
  void Line(const std::string& text, const std::string& comment) {
    std::string line(indent_, ' ');
    if (item_) {
      line.replace(line.size() - 2, 2, "- ");
      item_ = false;
    }
    line += text;
    if (!comment.empty()) {
      if (!text.empty()) line += std::string(line.size() < 40 ? 40 - line.size() : 1, ' ');
      line += "# " + comment;
    }
    out_ << line << "\n";
  }
  std::ostringstream out_;
  int indent_ = 0;
  bool item_ = false;
};

void Point(Writer& w, const Eigen::Vector3d& p) {
  w.Number("north_m", p.x(), "m, NED");
  w.Number("east_m", p.y(), "m, NED");
  w.Number("down_m", p.z(), "m, NED");
}

// A target's keys; the primary's block has no role (it is the primary).
void TargetFields(Writer& w, const TargetSpec& t) {
  w.Value("name", Quoted(t.name));
  if (t.role != TargetRole::kPrimary) w.Value("role", TargetRoleName(t.role));
  if (t.tag_id >= 0) {
    w.Integer("tag_id", t.tag_id, "the world tag (role: target) that marks it");
  } else {
    w.Comment("tag_id: not set: the one world tag with role: target marks it");
  }
  if (t.track) {
    w.Open("track", "moves; starts at the first point");
    w.Number("speed_mps", t.track->speed_mps, "m/s along the points");
    w.Number("start_time_s", t.track->start_time_s, "s; waits at the first point until then");
    w.Open("points");
    for (const Eigen::Vector3d& p : t.track->points_in_nav) {
      w.Item();
      Point(w, p);
    }
    w.Close();
    w.Close();
  } else {
    Point(w, t.p_in_nav);
  }
  if (t.role != TargetRole::kDecoy) {
    w.Number("shot_time_s", t.shot_time_s, "s; snaps to the nearest frame");
  }
}

// camera.mount and the keys that go with it (docs/scenario-format.md): only
// those the loader accepts for that mount, so the print loads back.
void PrintMount(Writer& w, const CameraSpec& c) {
  switch (c.mount) {
    case CameraMountKind::kForward:
      w.Value("mount", CameraMountName(c.mount), "preset: fixed, azimuth 0, roll 0 (looks ahead)");
      break;
    case CameraMountKind::kSide:
      w.Value("mount", CameraMountName(c.mount),
              "preset: fixed, azimuth 90 deg, roll 0 (looks to starboard)");
      break;
    case CameraMountKind::kFixed:
      w.Value("mount", CameraMountName(c.mount));
      w.Number("azimuth_deg", c.azimuth_deg, "deg clockwise from body x, seen from above");
      w.Number("roll_deg", c.roll_deg, "deg about the optical axis");
      break;
    case CameraMountKind::kGimbal: {
      w.Value("mount", CameraMountName(c.mount),
              "pan/tilt per frame; the estimator uses the reported angles");
      const GimbalSpec& g = c.gimbal;
      w.Open("gimbal");
      switch (g.mode) {
        case GimbalMode::kPointAt:
          w.Value("mode", "point_at", "the optical axis through a ground point");
          w.Value("aim", g.aim == GimbalAim::kGoi      ? "goi"
                         : g.aim == GimbalAim::kTarget ? "target"
                                                       : "point");
          if (g.aim == GimbalAim::kPoint) {
            w.Open("point");
            Point(w, g.point_in_nav);
            w.Close();
          }
          break;
        case GimbalMode::kHoldDepression:
          w.Value("mode", "hold_depression", "stabilised against pitch and roll");
          w.Number("azimuth_deg", g.azimuth_deg, "deg clockwise from the heading");
          w.Number("depression_deg", g.depression_deg, "deg below the local horizontal");
          break;
        case GimbalMode::kSchedule:
          w.Value("mode", "schedule", "pan and tilt linearly interpolated in time");
          w.Open("schedule");
          for (const GimbalScheduleEntry& e : g.schedule) {
            w.Item();
            w.Number("time_s", e.time_s, "s");
            w.Number("pan_deg", e.pan_deg, "deg");
            w.Number("tilt_deg", e.tilt_deg, "deg");
          }
          w.Close();
          break;
      }
      w.Number("pan_min_deg", g.pan_min_deg, "deg");
      w.Number("pan_max_deg", g.pan_max_deg, "deg");
      w.Number("tilt_min_deg", g.tilt_min_deg, "deg");
      w.Number("tilt_max_deg", g.tilt_max_deg, "deg");
      w.Number("max_rate_deg_s", g.max_rate_deg_s, "deg/s, pan and tilt each; 0 = unlimited");
      w.Open("report", "reported = true + bias + N(0, sigma^2)");
      w.Number("bias_pan_deg", g.report.bias_pan_deg, "deg");
      w.Number("bias_tilt_deg", g.report.bias_tilt_deg, "deg");
      w.Number("sigma_pan_deg", g.report.sigma_pan_deg, "deg, 1 sigma");
      w.Number("sigma_tilt_deg", g.report.sigma_tilt_deg, "deg, 1 sigma");
      w.Close();
      w.Close();
      return;  // a gimbal has no fixed depression
    }
  }
  w.Number("depression_deg", c.depression_deg, "deg below the body x-y plane (beta)");
}

// camera: the mount and the intrinsics (fov_deg resolved to fx, fy, cx, cy).
void PrintCamera(Writer& w, const CameraSpec& c) {
  w.Open("camera");
  PrintMount(w, c);
  w.Number("frame_rate_hz", c.frame_rate_hz, "Hz");
  w.Integer("width_px", c.intrinsics.width_px, "px");
  w.Integer("height_px", c.intrinsics.height_px, "px");
  w.Number("fx_px", c.intrinsics.fx_px, "px (fov_deg resolves to these four)");
  w.Number("fy_px", c.intrinsics.fy_px, "px");
  w.Number("cx_px", c.intrinsics.cx_px, "px, OpenCV convention");
  w.Number("cy_px", c.intrinsics.cy_px, "px");
  w.Open("distortion", "OpenCV's model, unitless");
  const Distortion& d = c.intrinsics.distortion;
  w.Number("k1", d.k1);
  w.Number("k2", d.k2);
  w.Number("p1", d.p1);
  w.Number("p2", d.p2);
  w.Number("k3", d.k3);
  w.Close();
  w.Close();
}

// flight's block of its path kind (line, arc, waypoints or orbit).
void PrintFlightPath(Writer& w, const FlightSpec& f) {
  if (f.path == PathKind::kLine) {
    w.Open("line");
    w.Number("start_north_m", f.line.start_north_m, "m, NED");
    w.Number("start_east_m", f.line.start_east_m, "m, NED");
    w.Number("heading_deg", f.line.heading_deg, "deg clockwise from north");
    w.Number("length_m", f.line.length_m, "m");
    w.Close();
  } else if (f.path == PathKind::kArc) {
    w.Open("arc");
    w.Number("center_north_m", f.arc.center_north_m, "m, NED");
    w.Number("center_east_m", f.arc.center_east_m, "m, NED");
    w.Number("radius_m", f.arc.radius_m, "m");
    w.Number("start_angle_deg", f.arc.start_angle_deg, "deg, bearing from the centre at t = 0");
    w.Number("sweep_deg", f.arc.sweep_deg, "deg");
    w.Value("direction",
            f.arc.direction == ArcDirection::kClockwise ? "clockwise" : "counterclockwise",
            "seen from above");
    w.Close();
  } else if (f.path == PathKind::kWaypoints) {
    w.Open("waypoints", "latitude/longitude points shown as the NED metres they resolve to");
    w.Open("points");
    for (size_t i = 0; i < f.waypoints.points.size(); ++i) {
      const Waypoint& p = f.waypoints.points[i];
      w.Item();
      w.Number("north_m", p.north_m, "m, NED");
      w.Number("east_m", p.east_m, "m, NED");
      w.Number("altitude_m", p.altitude_m.value_or(f.altitude_m), "m above the origin");
      if (i + 1 < f.waypoints.points.size()) {
        w.Number("speed_mps", p.speed_mps.value_or(f.speed_mps), "m/s, the leg from here");
      }
    }
    w.Close();
    w.Number("max_climb_rate_mps", f.waypoints.max_climb_rate_mps, "m/s");
    w.Number("max_flight_path_angle_deg", f.waypoints.max_flight_path_angle_deg, "deg");
    w.Close();
  } else if (f.path == PathKind::kOrbit) {
    w.Open("orbit");
    w.Number("center_north_m", f.orbit.center_north_m, "m, NED");
    w.Number("center_east_m", f.orbit.center_east_m, "m, NED");
    w.Number("radius_m", f.orbit.radius_m, "m");
    w.Number("start_angle_deg", f.orbit.start_angle_deg, "deg, bearing from the centre at t = 0");
    w.Value("direction",
            f.orbit.direction == ArcDirection::kClockwise ? "clockwise" : "counterclockwise",
            "seen from above");
    if (f.orbit.turns > 0.0) {
      w.Number("turns", f.orbit.turns, "full circles");
    } else {
      w.Number("duration_s", f.orbit.duration_s, "s");
    }
    w.Close();
  }
}

// flight: the path, the speeds and limits, the wind and the jitter.
void PrintFlight(Writer& w, const FlightSpec& f) {
  w.Open("flight");
  // A switch without a default: a new path kind does not compile until it
  // is printed here too (its keys, as docs/scenario-format.md lists them).
  switch (f.path) {
    case PathKind::kLine:
      w.Value("path", "line");
      break;
    case PathKind::kArc:
      w.Value("path", "arc");
      break;
    case PathKind::kWaypoints:
      w.Value("path", "waypoints");
      break;
    case PathKind::kOrbit:
      w.Value("path", "orbit");
      break;
  }
  w.Number("altitude_m", f.altitude_m, "m above the origin (down = -altitude_m)");
  w.Number("speed_mps", f.speed_mps, "m/s");
  PrintFlightPath(w, f);
  w.Number("bank_limit_deg", f.bank_limit_deg, "deg, phi_max of a coordinated turn");
  w.Bool("bank", f.bank);
  w.Open("wind", "the air's velocity");
  w.Number("north_mps", f.wind.north_mps, "m/s, NED");
  w.Number("east_mps", f.wind.east_mps, "m/s, NED");
  w.Close();
  w.Open("jitter", "added to the true attitude");
  w.Number("sigma_deg", f.jitter.sigma_deg, "deg rms per axis; 0 = none");
  w.Number("bandwidth_hz", f.jitter.bandwidth_hz, "Hz");
  w.Value("seed", std::to_string(f.jitter.seed));
  w.Close();
  w.Close();
}

// sensors: the simulated noise.
void PrintSensors(Writer& w, const Scenario& s) {
  const SensorSpec& n = s.sensors;
  w.Open("sensors", "the noise that is simulated (synthetic mode; GPS, baro, AHRS in both)");
  w.Number("gps_rate_hz", n.gps_rate_hz, "Hz");
  w.Number("sigma_horizontal_m", n.sigma_horizontal_m, "m, 1 sigma");
  w.Number("sigma_baro_m", n.sigma_baro_m, "m, 1 sigma");
  w.Number("yaw_bias_deg", n.yaw_bias_deg, "deg (delta psi)");
  w.Number("sigma_yaw_deg", n.sigma_yaw_deg, "deg, 1 sigma");
  w.Number("sigma_pitch_deg", n.sigma_pitch_deg, "deg, 1 sigma");
  w.Number("sigma_roll_deg", n.sigma_roll_deg, "deg, 1 sigma");
  w.Number("sigma_px", n.sigma_px,
           s.has_world ? "px, 1 sigma; rendered mode: assumed, not added" : "px, 1 sigma");
  w.Close();
}

// goi, target and (when there are any) targets.
void PrintTargets(Writer& w, const Scenario& s) {
  w.Open("goi");
  Point(w, s.goi.p_in_nav);
  w.Close();
  w.Open("target", "the primary target: Tables II-V, Monte Carlo, sweeps");
  TargetFields(w, s.target);
  w.Close();
  if (!s.other_targets.empty()) {
    w.Open("targets", "geolocated (secondary) or only detected (decoy), each scored per frame");
    for (const TargetSpec& t : s.other_targets) {
      w.Item();
      TargetFields(w, t);
    }
    w.Close();
  }
}

// estimator, with the noise model it assumes.
void PrintEstimator(Writer& w, const Scenario& s) {
  const EstimatorSpec& e = s.estimator;
  w.Open("estimator");
  w.Value("linearization",
          e.linearization == WlsLinearization::kPaperSingle ? "paper_single" : "iterated");
  w.Integer("max_wls_iterations", e.max_wls_iterations);
  w.Number("wls_step_tolerance_deg", e.wls_step_tolerance_deg, "deg");
  w.Integer("l1", e.l1, "GPS samples; 0 = int(N/2)");
  w.Integer("l2", e.l2, "GPS samples; 0 = int(N/2)");
  w.Value("rectification", e.rectification == OverflightRectification::kMountOnly
                               ? "mount_only"
                               : "measured_attitude");
  w.Number("fixed_point_tolerance_deg", e.fixed_point_tolerance_deg, "deg");
  w.Integer("fixed_point_max_iterations", e.fixed_point_max_iterations);
  w.Number("initial_yaw_bias_deg", e.initial_yaw_bias_deg, "deg");
  w.Number("terrain_height_error_m", e.terrain_height_error_m, "m");
  std::string methods;
  for (const std::string& m : e.methods) methods += (methods.empty() ? "" : ", ") + m;
  w.Value("methods", "[" + methods + "]");
  const SensorSpec assumed = e.noise_model.Applied(s.sensors);
  w.Open("noise_model", "the noise the estimators assume");
  w.Number("sigma_horizontal_m", assumed.sigma_horizontal_m, "m");
  w.Number("sigma_baro_m", assumed.sigma_baro_m, "m");
  w.Number("sigma_yaw_deg", assumed.sigma_yaw_deg, "deg");
  w.Number("sigma_pitch_deg", assumed.sigma_pitch_deg, "deg");
  w.Number("sigma_roll_deg", assumed.sigma_roll_deg, "deg");
  w.Number("sigma_px", assumed.sigma_px, "px");
  if (s.camera.mount == CameraMountKind::kGimbal) {
    // Only a gimbal's bearings have reported angles (Scenario::Check).
    const GimbalReportSpec report = e.noise_model.AppliedToReport(s.camera.gimbal.report);
    w.Number("sigma_pan_deg", report.sigma_pan_deg, "deg, the gimbal's reported pan");
    w.Number("sigma_tilt_deg", report.sigma_tilt_deg, "deg, the gimbal's reported tilt");
  }
  w.Close();
  w.Close();
}

// renderer and detector.
void PrintDetector(Writer& w, const Scenario& s) {
  w.Value("renderer", s.renderer == RendererBackend::kEmbree ? "embree" : "osmesa");
  const DetectorSpec& dt = s.detector;
  w.Open("detector");
  w.Number("quad_decimate", dt.quad_decimate);
  w.Number("quad_sigma", dt.quad_sigma, "px");
  w.Bool("refine_edges", dt.refine_edges);
  w.Number("decode_sharpening", dt.decode_sharpening);
  w.Integer("max_hamming", dt.max_hamming, "bits");
  w.Integer("threads", dt.threads);
  w.Close();
}

// world.ground: its kind and the keys that go with it.
void PrintGround(Writer& w, const GroundSpec& gr) {
  w.Open("ground");
  if (gr.kind != GroundKind::kGltf) {
    w.Value("kind", gr.kind == GroundKind::kPlane         ? "plane"
                    : gr.kind == GroundKind::kTiltedPlane ? "tilted_plane"
                                                          : "heightmap");
    if (gr.kind == GroundKind::kHeightmap) {
      w.Value("file", Quoted(gr.file), "relative to the scenario file");
      w.Number("resolution_m", gr.resolution_m, "m between samples (0: the GeoTIFF's)");
      w.Number("height_scale_m", gr.height_scale_m, "m per count, up");
    }
    w.Value("texture", Quoted(gr.texture), "relative to the scenario file");
    w.Number("texture_size_m", gr.texture_size_m, "m per texture tile");
    w.Number("down_m", gr.down_m,
             gr.kind == GroundKind::kHeightmap ? "m, NED, of count 0" : "m, NED");
    w.Number("albedo", gr.albedo);
    if (gr.kind != GroundKind::kPlane) {
      w.Number("north_m", gr.north_m,
               gr.kind == GroundKind::kHeightmap ? "m, the map's centre" : "m, where down_m holds");
      w.Number("east_m", gr.east_m, "m");
    }
    if (gr.kind == GroundKind::kTiltedPlane) {
      w.Number("slope_deg", gr.slope_deg, "deg");
      w.Number("aspect_deg", gr.aspect_deg, "deg clockwise from north, downhill");
    }
  } else {
    w.Value("kind", "gltf");
    w.Value("gltf", Quoted(gr.gltf), "relative to the scenario file");
  }
  w.Close();
}

// world: the ground, the tags and the models.
void PrintWorld(Writer& w, const WorldSpec& world) {
  w.Open("world");
  PrintGround(w, world.ground);
  if (world.tags.empty()) w.Value("tags", "[]");
  if (!world.tags.empty()) w.Open("tags");
  for (const TagSpec& t : world.tags) {
    w.Item();
    w.Value("family", t.family);
    w.Integer("id", t.id);
    w.Number("size_m", t.size_m, "m, the black border square");
    Point(w, t.p_in_nav);
    w.Number("yaw_deg", t.yaw_deg, "deg clockwise from north");
    w.Value("role", TagRoleName(t.role));
    w.Number("black_albedo", t.black_albedo);
    w.Number("white_albedo", t.white_albedo);
  }
  if (!world.tags.empty()) w.Close();
  if (world.models.empty()) w.Value("models", "[]");
  if (!world.models.empty()) w.Open("models");
  for (const ModelSpec& m : world.models) {
    w.Item();
    w.Value("gltf", Quoted(m.gltf), "relative to the scenario file");
    Point(w, m.p_in_nav);
    w.Number("yaw_deg", m.yaw_deg, "deg clockwise from north");
    w.Number("scale", m.scale);
  }
  if (!world.models.empty()) w.Close();
  w.Close();
}

// render: the renderer's settings.
void PrintRender(Writer& w, const RenderSpec& r) {
  w.Open("render");
  w.Integer("spp", r.spp, "samples per pixel");
  w.Value("seed", std::to_string(r.seed));
  w.Number("exposure", r.exposure);
  w.Number("gamma", r.gamma);
  w.Number("sun_azimuth_deg", r.sun_azimuth_deg, "deg clockwise from north");
  w.Number("sun_elevation_deg", r.sun_elevation_deg, "deg");
  w.Number("sun_irradiance", r.sun_irradiance);
  w.Number("sky_ambient", r.sky_ambient);
  w.Bool("shadows", r.shadows);
  w.Open("noise");
  w.Number("electrons_at_white", r.noise.electrons_at_white, "e-");
  w.Number("read_noise_e", r.noise.read_noise_e, "e- rms");
  w.Close();
  w.Number("exposure_time_s", r.exposure_time_s, "s");
  w.Bool("motion_blur", r.motion_blur);
  w.Value("output", r.output == RenderOutput::kGrey ? "grey" : "rgb");
  w.Bool("depth_exr", r.depth_exr);
  w.Bool("id_mask", r.id_mask);
  if (r.region == RenderRegion::kDefault) {
    w.Comment(
        "region: not set: tags for run (full with --save-frames, --export-dataset), "
        "montecarlo, sweep, budget; full for render and with renderer osmesa");
  } else {
    w.Value("region", RenderRegionName(r.region));
  }
  w.Close();
}

}  // namespace

std::string PrintResolvedScenario(const Scenario& s) {
  Writer w;
  w.Comment("resolved: every key with its value, defaults filled in (docs/scenario-format.md)");
  w.Value("name", Quoted(s.name));
  w.Value("maneuver", ManeuverName(s.maneuver));
  w.Open("geodetic_origin");
  w.Number("latitude_deg", s.geodetic_origin.latitude_deg, "deg, WGS84");
  w.Number("longitude_deg", s.geodetic_origin.longitude_deg, "deg, WGS84");
  w.Number("height_m", s.geodetic_origin.height_m, "m, ellipsoidal");
  w.Close();

  PrintCamera(w, s.camera);
  PrintFlight(w, s.flight);
  PrintSensors(w, s);
  PrintTargets(w, s);
  PrintEstimator(w, s);
  PrintDetector(w, s);
  if (s.has_world) {
    PrintWorld(w, s.world);
    PrintRender(w, s.render);
  }
  return w.Text();
}

}  // namespace geoloc::scenes
