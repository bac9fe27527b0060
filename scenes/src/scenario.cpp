#include "geoloc/scenes/scenario.h"

#include <cmath>
#include <sstream>

#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/terrain.h"
#include "target_check.h"

namespace geoloc::scenes {
namespace {

std::string Num(double value) { return MessageNumber(value, 10); }

// Each returns "" when the value is fine, else the message. NaN fails all.
std::string Positive(const std::string& field, double value) {
  if (std::isfinite(value) && value > 0.0) return "";
  return field + " must be > 0 (got " + Num(value) + ")";
}

std::string NonNegative(const std::string& field, double value) {
  if (std::isfinite(value) && value >= 0.0) return "";
  return field + " must be >= 0 (got " + Num(value) + ")";
}

std::string Finite(const std::string& field, double value) {
  if (std::isfinite(value)) return "";
  return field + " must be a finite number (got " + Num(value) + ")";
}

std::string InRange(const std::string& field, double value, double lo, double hi) {
  if (value >= lo && value <= hi) return "";
  return field + " must be in [" + Num(lo) + ", " + Num(hi) + "] (got " + Num(value) + ")";
}

std::string AtLeast(const std::string& field, int value, int lo) {
  if (value >= lo) return "";
  return field + " must be >= " + std::to_string(lo) + " (got " + std::to_string(value) + ")";
}

std::string FirstProblem(std::initializer_list<std::string> problems) {
  for (const std::string& p : problems) {
    if (!p.empty()) return p;
  }
  return "";
}

// (0, hi]: positive and at most `hi`, with the unit in the message.
std::string PositiveAtMost(const std::string& field, double value, double hi,
                           const std::string& unit, const std::string& why) {
  if (std::isfinite(value) && value > 0.0 && value <= hi) return "";
  return field + " must be in (0, " + Num(hi) + "] " + unit + " (got " + Num(value) + "); " + why;
}

// The ranges of the keys of the path kind in use (each kind's builder then
// checks what can be flown).
std::string CheckPathFields(const FlightSpec& f) {
  switch (f.path) {
    case PathKind::kLine:
      return FirstProblem({Finite("flight.line.start_north_m", f.line.start_north_m),
                           Finite("flight.line.start_east_m", f.line.start_east_m),
                           Finite("flight.line.heading_deg", f.line.heading_deg),
                           PositiveAtMost("flight.line.length_m", f.line.length_m, kMaxPathLengthM,
                                          "m", "one pass of a study flight")});
    case PathKind::kArc: {
      std::string p = FirstProblem({Finite("flight.arc.center_north_m", f.arc.center_north_m),
                                    Finite("flight.arc.center_east_m", f.arc.center_east_m),
                                    PositiveAtMost("flight.arc.radius_m", f.arc.radius_m,
                                                   kMaxPathLengthM, "m", "a loiter radius"),
                                    Finite("flight.arc.start_angle_deg", f.arc.start_angle_deg)});
      if (!p.empty()) return p;
      if (!(f.arc.sweep_deg > 0.0 && f.arc.sweep_deg <= 4 * 360.0)) {
        return "flight.arc.sweep_deg must be in (0, 1440] degrees (got " + Num(f.arc.sweep_deg) +
               ")";
      }
      return "";
    }
    case PathKind::kOrbit: {
      const OrbitPath& o = f.orbit;
      std::string p = FirstProblem({Finite("flight.orbit.center_north_m", o.center_north_m),
                                    Finite("flight.orbit.center_east_m", o.center_east_m),
                                    PositiveAtMost("flight.orbit.radius_m", o.radius_m,
                                                   kMaxPathLengthM, "m", "a loiter radius"),
                                    Finite("flight.orbit.start_angle_deg", o.start_angle_deg)});
      if (!p.empty()) return p;
      const bool by_turns = o.turns != 0.0;
      const bool by_time = o.duration_s != 0.0;
      if (by_turns == by_time) {
        return "flight.orbit needs exactly one of turns and duration_s (got " +
               std::string(by_turns ? "both" : "neither") + ")";
      }
      if (by_turns) {
        return PositiveAtMost("flight.orbit.turns", o.turns, 1000.0, "circles",
                              "full circles flown");
      }
      return PositiveAtMost("flight.orbit.duration_s", o.duration_s, kMaxDurationS, "s",
                            "the loiter's length");
    }
    case PathKind::kWaypoints: {
      const WaypointPath& w = f.waypoints;
      if (w.points.size() < 2 || w.points.size() > kMaxWaypoints) {
        return "flight.waypoints.points must hold 2 to " + std::to_string(kMaxWaypoints) +
               " points (got " + std::to_string(w.points.size()) + ")";
      }
      std::string p = FirstProblem(
          {PositiveAtMost("flight.waypoints.max_climb_rate_mps", w.max_climb_rate_mps, kMaxSpeedMps,
                          "m/s", "the vertical speed limit of a leg"),
           PositiveAtMost("flight.waypoints.max_flight_path_angle_deg", w.max_flight_path_angle_deg,
                          60.0, "degrees", "the climb or descent angle limit of a leg")});
      if (!p.empty()) return p;
      for (size_t i = 0; i < w.points.size(); ++i) {
        const Waypoint& pt = w.points[i];
        const std::string at = "flight.waypoints.points[" + std::to_string(i) + "]";
        p = FirstProblem(
            {Finite(at + ".north_m", pt.north_m), Finite(at + ".east_m", pt.east_m),
             std::abs(pt.north_m) <= kMaxPathLengthM && std::abs(pt.east_m) <= kMaxPathLengthM
                 ? std::string()
                 : at + " must lie within " + Num(kMaxPathLengthM) +
                       " m of the navigation origin on each axis (got " + Num(pt.north_m) + ", " +
                       Num(pt.east_m) + ")",
             pt.altitude_m ? PositiveAtMost(at + ".altitude_m", *pt.altitude_m, kMaxAltitudeM, "m",
                                            "the height above the navigation origin")
                           : std::string(),
             pt.speed_mps ? PositiveAtMost(at + ".speed_mps", *pt.speed_mps, kMaxSpeedMps, "m/s",
                                           "the ground speed of the leg from here")
                          : std::string()});
        if (!p.empty()) return p;
      }
      return "";
    }
  }
  return "";
}

std::string CheckFlight(const FlightSpec& f, double* duration_s, bool* climbs) {
  std::string p = FirstProblem(
      {PositiveAtMost("flight.altitude_m", f.altitude_m, kMaxAltitudeM, "m",
                      "the UAV's height above the navigation origin"),
       PositiveAtMost("flight.speed_mps", f.speed_mps, kMaxSpeedMps, "m/s", "a UAV's ground speed"),
       PositiveAtMost("flight.bank_limit_deg", f.bank_limit_deg, kMaxBankLimitDeg, "degrees",
                      "the steepest bank of a coordinated turn"),
       Finite("flight.wind.north_mps", f.wind.north_mps),
       Finite("flight.wind.east_mps", f.wind.east_mps),
       InRange("flight.jitter.sigma_deg", f.jitter.sigma_deg, 0.0, 10.0),
       PositiveAtMost("flight.jitter.bandwidth_hz", f.jitter.bandwidth_hz, kMaxRateHz, "Hz",
                      "the highest jitter tone")});
  if (!p.empty()) return p;
  p = CheckPathFields(f);
  if (!p.empty()) return p;
  const FlightPathOrProblem built = BuildFlightPath(f);
  if (!built.problem.empty()) return built.problem;
  *duration_s = built.path.duration_s();
  *climbs = built.path.Climbs();
  if (!(*duration_s <= kMaxDurationS)) {
    return "the flight lasts " + Num(*duration_s) + " s, over the limit of " + Num(kMaxDurationS) +
           " s; shorten flight.line.length_m, flight.arc.sweep_deg, flight.orbit or "
           "flight.waypoints, or fly faster";
  }
  return "";
}

std::string Unit(const std::string& field, double value) {
  if (value >= 0.0 && value <= 1.0) return "";
  return field + " must be in [0, 1] (got " + Num(value) + ")";
}

// The terrain kinds' keys (scenes/terrain.h).
std::string CheckTerrainKeys(const GroundSpec& g) {
  std::string p = FirstProblem({Finite("world.ground.north_m", g.north_m),
                                Finite("world.ground.east_m", g.east_m),
                                InRange("world.ground.slope_deg", g.slope_deg, 0.0, 60.0),
                                Finite("world.ground.aspect_deg", g.aspect_deg)});
  if (!p.empty()) return p;
  if (g.kind != GroundKind::kHeightmap) return "";
  if (g.file.empty()) return "world.ground.file must name a heightmap file when kind is heightmap";
  if (!(g.resolution_m >= 0.0 && g.resolution_m <= 1000.0)) {
    return "world.ground.resolution_m must be in (0, 1000] metres between samples, or 0 to take "
           "the GeoTIFF's pixel size (got " +
           Num(g.resolution_m) + ")";
  }
  return FirstProblem({InRange("world.ground.height_scale_m", g.height_scale_m, 1e-9, 1000.0)});
}

std::string CheckWorld(const Scenario& s) {
  const WorldSpec& w = s.world;
  const GroundSpec& g = w.ground;
  std::string p;
  if (g.kind != GroundKind::kGltf) {
    p = FirstProblem({Positive("world.ground.texture_size_m", g.texture_size_m),
                      Finite("world.ground.down_m", g.down_m),
                      Unit("world.ground.albedo", g.albedo)});
    if (!p.empty()) return p;
    if (!g.gltf.empty()) {
      return "world.ground.gltf is only used with world.ground.kind: gltf; remove it or set kind: "
             "gltf";
    }
  } else if (g.gltf.empty()) {
    return "world.ground.gltf must name a glTF 2.0 file when world.ground.kind is gltf";
  }
  p = CheckTerrainKeys(g);
  if (!p.empty()) return p;
  for (size_t i = 0; i < w.tags.size(); ++i) {
    const TagSpec& t = w.tags[i];
    const std::string at = "world.tags[" + std::to_string(i) + "]";
    if (t.family.empty()) return at + ".family must name an AprilTag family (e.g. tag36h11)";
    if (t.id < 0) return at + ".id must be >= 0 (got " + std::to_string(t.id) + ")";
    p = FirstProblem({Positive(at + ".size_m", t.size_m), Finite(at + ".north_m", t.p_in_nav.x()),
                      Finite(at + ".east_m", t.p_in_nav.y()),
                      Finite(at + ".down_m", t.p_in_nav.z()), Finite(at + ".yaw_deg", t.yaw_deg),
                      Unit(at + ".black_albedo", t.black_albedo),
                      Unit(at + ".white_albedo", t.white_albedo)});
    if (!p.empty()) return p;
    if (t.role == TagRole::kGoi && (t.p_in_nav - s.goi.p_in_nav).norm() > 1e-3) {
      return at + " has role goi but its centre (" + Num(t.p_in_nav.x()) + ", " +
             Num(t.p_in_nav.y()) + ", " + Num(t.p_in_nav.z()) + ") is not goi (" +
             Num(s.goi.p_in_nav.x()) + ", " + Num(s.goi.p_in_nav.y()) + ", " +
             Num(s.goi.p_in_nav.z()) + "); give both the same north_m, east_m, down_m";
    }
  }
  p = CheckTargetTags(s);
  if (!p.empty()) return p;
  // Tags on a tilted plane (no file to read): on it, and not buried. A
  // heightmap's are checked where it is read (scenes/heightmap_reader.h).
  if (g.kind == GroundKind::kTiltedPlane) {
    p = CheckTagsOnTerrain(w.tags, Terrain::FromGround(g));
    if (!p.empty()) return p;
  }
  for (size_t i = 0; i < w.models.size(); ++i) {
    const ModelSpec& m = w.models[i];
    const std::string at = "world.models[" + std::to_string(i) + "]";
    if (m.gltf.empty()) return at + ".gltf must name a glTF 2.0 file";
    p = FirstProblem({Finite(at + ".north_m", m.p_in_nav.x()),
                      Finite(at + ".east_m", m.p_in_nav.y()),
                      Finite(at + ".down_m", m.p_in_nav.z()), Finite(at + ".yaw_deg", m.yaw_deg),
                      Positive(at + ".scale", m.scale)});
    if (!p.empty()) return p;
  }
  return "";
}

std::string CheckRender(const RenderSpec& r) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(r.spp))));
  if (r.spp < 1 || r.spp > 256 || n * n != r.spp) {
    return "render.spp must be a square number in [1, 256] (1, 4, 9, 16, ...) (got " +
           std::to_string(r.spp) + ")";
  }
  std::string p = FirstProblem({
      Positive("render.exposure", r.exposure),
      Positive("render.gamma", r.gamma),
      Finite("render.sun_azimuth_deg", r.sun_azimuth_deg),
      NonNegative("render.sun_irradiance", r.sun_irradiance),
      NonNegative("render.sky_ambient", r.sky_ambient),
      NonNegative("render.noise.electrons_at_white", r.noise.electrons_at_white),
      NonNegative("render.noise.read_noise_e", r.noise.read_noise_e),
      NonNegative("render.exposure_time_s", r.exposure_time_s),
  });
  if (!p.empty()) return p;
  if (!(r.sun_elevation_deg > 0.0 && r.sun_elevation_deg <= 90.0)) {
    return "render.sun_elevation_deg must be in (0, 90] degrees (got " + Num(r.sun_elevation_deg) +
           ")";
  }
  if (r.noise.read_noise_e > 0.0 && r.noise.electrons_at_white == 0.0) {
    return "render.noise.read_noise_e needs render.noise.electrons_at_white > 0 (the electrons "
           "that make full scale)";
  }
  if (r.motion_blur && r.spp == 1) {
    return "render.motion_blur needs render.spp > 1 (the samples are spread over the exposure)";
  }
  if (r.motion_blur && !(r.exposure_time_s > 0.0)) {
    return "render.motion_blur needs render.exposure_time_s > 0";
  }
  return "";
}

// The camera's mount (a gimbal's settings, or a fixed mount's angles), frame
// rate and intrinsics, the model invertible over the image.
std::string CheckCamera(const CameraSpec& camera) {
  std::string p;
  if (camera.mount == CameraMountKind::kGimbal) {
    p = camera.gimbal.Check();
    if (!p.empty()) return p;
  } else if (!(camera.depression_deg >= 0.0 && camera.depression_deg < 90.0)) {
    return "camera.depression_deg must be in [0, 90) degrees (got " + Num(camera.depression_deg) +
           ")";
  }
  if (!(std::isfinite(camera.azimuth_deg) && std::fabs(camera.azimuth_deg) <= 360.0)) {
    return "camera.azimuth_deg must be in [-360, 360] degrees (got " + Num(camera.azimuth_deg) +
           ")";
  }
  if (!(std::isfinite(camera.roll_deg) && std::fabs(camera.roll_deg) <= 180.0)) {
    return "camera.roll_deg must be in [-180, 180] degrees (got " + Num(camera.roll_deg) + ")";
  }
  p = PositiveAtMost("camera.frame_rate_hz", camera.frame_rate_hz, kMaxRateHz, "Hz",
                     "a camera's frame rate");
  if (!p.empty()) return p;
  p = camera.intrinsics.Check();
  if (!p.empty()) return "camera." + p;
  p = CameraModel(camera.intrinsics).CheckInvertible();
  if (!p.empty()) return "camera." + p;
  return "";
}

// What the flight's duration and altitude profile allow: an overflight
// must be level (eq (11)); a rate-limited gimbal's servo steps and the
// camera frames are bounded.
std::string CheckFlightBounds(const CameraSpec& camera, Maneuver maneuver, double duration_s,
                              bool climbs) {
  // Eq (11) triangulates the GOI from the disparity between two views at one
  // altitude along one straight track (Fig. 2); a change of altitude between
  // the views is not in it. The loiter's eqs (13)-(14) triangulate in 3-D
  // from the measured positions, so they take a climbing flight.
  if (climbs && maneuver == Maneuver::kOverflight) {
    return "maneuver: overflight needs a level flight: its relative altitude, eq (11), comes "
           "from the disparity between views at one altitude, but flight.waypoints changes "
           "altitude; give every waypoint the same altitude_m, or use maneuver: loiter, whose "
           "eqs (13)-(14) triangulate in 3-D";
  }
  // A rate-limited gimbal is followed from t = 0 on a fixed step
  // (GimbalTrack, camera_pose.h): its steps are bounded as the frames are.
  if (camera.mount == CameraMountKind::kGimbal && camera.gimbal.max_rate_deg_s > 0.0 &&
      duration_s / kGimbalServoStepS > kMaxGimbalServoSteps) {
    return "camera.gimbal.max_rate_deg_s: a rate-limited gimbal is followed from t = 0 in steps "
           "of " +
           Num(kGimbalServoStepS) + " s, at most " + Num(kMaxGimbalServoSteps) + " (" +
           Num(kMaxGimbalServoSteps * kGimbalServoStepS) + " s of flight), but the flight lasts " +
           Num(duration_s) +
           " s; shorten the flight or set camera.gimbal.max_rate_deg_s: 0 (no rate limit)";
  }
  // The counts the frame and GPS loops allocate, bounded before any int
  // conversion (the flight and rate bounds above keep them finite).
  if (duration_s * camera.frame_rate_hz > kMaxFrames) {
    return "the flight has " + Num(std::floor(duration_s * camera.frame_rate_hz) + 1) +
           " camera frames, over the limit of " + Num(kMaxFrames) + " (" + Num(duration_s) +
           " s at camera.frame_rate_hz " + Num(camera.frame_rate_hz) +
           "); lower the frame rate or shorten the flight";
  }
  return "";
}

// The sensors' rates and sigmas, and the GPS samples the flight gives.
std::string CheckSensors(const SensorSpec& sensors, double duration_s) {
  std::string p;
  p = FirstProblem({
      PositiveAtMost("sensors.gps_rate_hz", sensors.gps_rate_hz, kMaxRateHz, "Hz",
                     "a GPS receiver's output rate"),
      NonNegative("sensors.sigma_horizontal_m", sensors.sigma_horizontal_m),
      NonNegative("sensors.sigma_baro_m", sensors.sigma_baro_m),
      Finite("sensors.yaw_bias_deg", sensors.yaw_bias_deg),
      NonNegative("sensors.sigma_yaw_deg", sensors.sigma_yaw_deg),
      NonNegative("sensors.sigma_pitch_deg", sensors.sigma_pitch_deg),
      NonNegative("sensors.sigma_roll_deg", sensors.sigma_roll_deg),
      NonNegative("sensors.sigma_px", sensors.sigma_px),
  });
  if (!p.empty()) return p;

  if (duration_s * sensors.gps_rate_hz > kMaxGpsSamples) {
    return "the flight has " + Num(std::floor(duration_s * sensors.gps_rate_hz) + 1) +
           " GPS samples, over the limit of " + Num(kMaxGpsSamples) +
           "; lower sensors.gps_rate_hz or shorten the flight";
  }
  return "";
}

// The GOI and the primary target finite, the shot within the flight.
std::string CheckPoints(const PointSpec& goi, const TargetSpec& target, const FlightSpec& flight,
                        double duration_s) {
  std::string p;
  p = FirstProblem({
      Finite("goi.north_m", goi.p_in_nav.x()),
      Finite("goi.east_m", goi.p_in_nav.y()),
      Finite("goi.down_m", goi.p_in_nav.z()),
      Finite("target.north_m", target.p_in_nav.x()),
      Finite("target.east_m", target.p_in_nav.y()),
      Finite("target.down_m", target.p_in_nav.z()),
  });
  if (!p.empty()) return p;
  if (!(target.shot_time_s >= 0.0 && target.shot_time_s <= duration_s)) {
    const char* lasts = "";
    switch (flight.path) {
      case PathKind::kLine:
        lasts = "flight.line.length_m / flight.speed_mps";
        break;
      case PathKind::kArc:
        lasts = "flight.arc.radius_m * sweep / flight.speed_mps";
        break;
      case PathKind::kOrbit:
        lasts = "flight.orbit.turns or duration_s";
        break;
      case PathKind::kWaypoints:
        lasts = "the legs and turns of flight.waypoints";
        break;
    }
    return "target.shot_time_s must be within the flight, [0, " + Num(duration_s) + "] s (got " +
           Num(target.shot_time_s) + "); the flight lasts " + lasts;
  }
  return "";
}

// The estimator's settings; a gimbal's report noise only with a gimbal.
std::string CheckEstimator(const EstimatorSpec& estimator, const CameraSpec& camera) {
  std::string p;
  p = estimator.Check();
  if (!p.empty()) return p;
  // A gimbal's report noise means nothing for a fixed mount, whose bearings
  // have no angles; say so rather than ignore it.
  if (camera.mount != CameraMountKind::kGimbal) {
    for (const auto& [key, value] :
         {std::pair{"sigma_pan_deg", estimator.noise_model.sigma_pan_deg},
          std::pair{"sigma_tilt_deg", estimator.noise_model.sigma_tilt_deg}}) {
      if (value) {
        return std::string("estimator.noise_model.") + key +
               " is the noise of a gimbal's reported angle, but camera.mount is not gimbal (a "
               "fixed mount reports no angles); remove it or set camera.mount: gimbal";
      }
    }
  }
  return "";
}

}  // namespace

std::string EstimatorSpec::Check() const {
  return FirstProblem({
      AtLeast("estimator.max_wls_iterations", max_wls_iterations, 1),
      Positive("estimator.wls_step_tolerance_deg", wls_step_tolerance_deg),
      AtLeast("estimator.l1", l1, 0),
      AtLeast("estimator.l2", l2, 0),
      Positive("estimator.fixed_point_tolerance_deg", fixed_point_tolerance_deg),
      AtLeast("estimator.fixed_point_max_iterations", fixed_point_max_iterations, 1),
      Finite("estimator.initial_yaw_bias_deg", initial_yaw_bias_deg),
      Finite("estimator.terrain_height_error_m", terrain_height_error_m),
      NonNegative("estimator.noise_model.sigma_horizontal_m",
                  noise_model.sigma_horizontal_m.value_or(0.0)),
      NonNegative("estimator.noise_model.sigma_baro_m", noise_model.sigma_baro_m.value_or(0.0)),
      NonNegative("estimator.noise_model.sigma_yaw_deg", noise_model.sigma_yaw_deg.value_or(0.0)),
      NonNegative("estimator.noise_model.sigma_pitch_deg",
                  noise_model.sigma_pitch_deg.value_or(0.0)),
      NonNegative("estimator.noise_model.sigma_roll_deg", noise_model.sigma_roll_deg.value_or(0.0)),
      NonNegative("estimator.noise_model.sigma_px", noise_model.sigma_px.value_or(0.0)),
      InRange("estimator.noise_model.sigma_pan_deg", noise_model.sigma_pan_deg.value_or(0.0), 0.0,
              30.0),
      InRange("estimator.noise_model.sigma_tilt_deg", noise_model.sigma_tilt_deg.value_or(0.0), 0.0,
              30.0),
  });
}

std::string DetectorSpec::Check() const {
  return FirstProblem({
      InRange("detector.quad_decimate", quad_decimate, 1.0, 16.0),
      InRange("detector.quad_sigma", quad_sigma, 0.0, 10.0),
      NonNegative("detector.decode_sharpening", decode_sharpening),
      InRange("detector.max_hamming", max_hamming, 0, 3),
      // AprilTag 3.3's worker pool crashed intermittently with 2 threads in
      // our tests (TagDetection, ~50% of runs); rendering of the next frame
      // already runs beside the detector.
      threads == 1
          ? std::string()
          : "detector.threads must be 1 (got " + std::to_string(threads) +
                "): AprilTag 3.3's multi-threaded detection crashed intermittently here; the "
                "next frame renders beside the detector instead",
  });
}

const char* RenderRegionName(RenderRegion region) {
  switch (region) {
    case RenderRegion::kFull:
      return "full";
    case RenderRegion::kTags:
      return "tags";
    case RenderRegion::kDefault:
      break;
  }
  return "default";
}

std::string Scenario::Check() const {
  std::string p = FirstProblem({
      InRange("geodetic_origin.latitude_deg", geodetic_origin.latitude_deg, -90.0, 90.0),
      InRange("geodetic_origin.longitude_deg", geodetic_origin.longitude_deg, -180.0, 180.0),
      Finite("geodetic_origin.height_m", geodetic_origin.height_m),
  });
  if (!p.empty()) return p;

  p = CheckCamera(camera);
  if (!p.empty()) return p;
  double duration_s = 0.0;
  bool climbs = false;
  p = CheckFlight(flight, &duration_s, &climbs);
  if (!p.empty()) return p;
  p = CheckFlightBounds(camera, maneuver, duration_s, climbs);
  if (!p.empty()) return p;
  p = CheckSensors(sensors, duration_s);
  if (!p.empty()) return p;
  p = CheckPoints(goi, target, flight, duration_s);
  if (!p.empty()) return p;
  p = CheckTargets(*this, duration_s);
  if (!p.empty()) return p;

  p = CheckEstimator(estimator, camera);
  if (!p.empty()) return p;
  p = detector.Check();
  if (!p.empty()) return p;
  p = CheckWorld(*this);
  if (!p.empty()) return p;
  return CheckRender(render);
}

}  // namespace geoloc::scenes
