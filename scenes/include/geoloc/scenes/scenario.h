#pragma once
// A scenario: everything a run needs to know about the world, the flight, the
// sensors, the camera and the estimator. Loaded from YAML (scenario_loader.h);
// the file format is documented in docs/scenario-format.md. Frames and units
// follow docs/conventions.md: positions in the local NED navigation frame
// whose origin is `geodetic_origin`, angles in degrees in the file.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_mount.h"

namespace geoloc::scenes {

// Bounds on what a scenario may ask for, checked by Scenario::Check before
// anything is allocated; each is far beyond a real small-UAV study.
inline constexpr double kMaxRateHz = 1000.0;         // camera frame and GPS rates, Hz
inline constexpr double kMaxAltitudeM = 20000.0;     // flight.altitude_m
inline constexpr double kMaxSpeedMps = 300.0;        // flight.speed_mps
inline constexpr double kMaxPathLengthM = 100000.0;  // line length and arc radius, m
inline constexpr double kMaxDurationS = 36000.0;     // one flight, s (10 h)
inline constexpr double kMaxFrames = 100000;         // camera frames in one flight
inline constexpr double kMaxGpsSamples = 1000000;    // GPS samples in one flight
inline constexpr size_t kMaxWaypoints = 1000;        // flight.waypoints.points
inline constexpr double kMaxBankLimitDeg = 60.0;     // flight.bank_limit_deg, degrees
inline constexpr double kGravityMps2 = 9.80665;      // standard gravity, m/s^2 (turn radius)

enum class Maneuver { kOverflight, kLoiter };
enum class PathKind { kLine, kArc, kWaypoints, kOrbit };
enum class ArcDirection { kClockwise, kCounterClockwise };  // seen from above
enum class WlsLinearization { kPaperSingle, kIterated };
enum class OverflightRectification { kMountOnly, kMeasuredAttitude };

struct GeodeticOrigin {
  double latitude_deg = 0.0;   // WGS84 latitude of the NED origin, degrees
  double longitude_deg = 0.0;  // WGS84 longitude of the NED origin, degrees
  double height_m = 0.0;       // WGS84 ellipsoidal height of the NED origin, metres
};

struct CameraSpec {
  CameraMountKind mount = CameraMountKind::kForward;  // camera_mount.h
  double depression_deg = 45.0;  // fixed mounts: optical axis below the body x-y plane, deg (beta)
  double azimuth_deg = 0.0;      // mount fixed: clockwise from body x seen from above, degrees
  double roll_deg = 0.0;         // mount fixed: about the optical axis, degrees
  GimbalSpec gimbal;             // mount gimbal: camera.gimbal
  double frame_rate_hz = 4.0;    // camera frames per second
  CameraIntrinsics intrinsics;   // from fov_deg or from explicit fx/fy/cx/cy
};

struct LinePath {
  double start_north_m = 0.0;  // start position, NED metres
  double start_east_m = 0.0;
  double heading_deg = 0.0;  // track direction, degrees clockwise from north
  double length_m = 100.0;   // path length, metres
};

struct ArcPath {
  double center_north_m = 0.0;  // orbit centre, NED metres
  double center_east_m = 0.0;
  double radius_m = 73.0;        // orbit radius, metres
  double start_angle_deg = 0.0;  // bearing of the UAV from the centre at t = 0, deg from north
  double sweep_deg = 270.0;      // arc flown, degrees (> 0)
  ArcDirection direction = ArcDirection::kClockwise;
};

// One point of a waypoint flight (`flight.waypoints.points[i]`). Given in
// the file as north_m/east_m or as latitude_deg/longitude_deg, which the
// loader turns into NED metres (GeographicLib's LocalCartesian about
// geodetic_origin), so the struct holds NED only.
struct Waypoint {
  double north_m = 0.0;  // NED metres
  double east_m = 0.0;
  std::optional<double> altitude_m;  // height above the NED origin, metres; unset = flight's
  std::optional<double>
      speed_mps;  // ground speed of the leg that starts here, m/s; unset = flight's
};

// Straight legs between waypoints, the turns at the interior waypoints flown
// as fillet arcs of the coordinated-turn radius r = v^2 / (g tan(bank_limit))
// (waypoint_path.cpp); the altitude changes along each leg's straight part.
struct WaypointPath {
  std::vector<Waypoint> points;             // at least 2, at most kMaxWaypoints
  double max_climb_rate_mps = 2.0;          // |vertical speed| limit on a leg, metres/second
  double max_flight_path_angle_deg = 10.0;  // |climb or descent angle| limit, degrees
};

// A loiter about a point at flight.altitude_m and flight.speed_mps
// (orbit_path.cpp); it lasts duration_s or `turns` full circles.
struct OrbitPath {
  double center_north_m = 0.0;  // orbit centre, NED metres (or from latitude/longitude)
  double center_east_m = 0.0;
  double radius_m = 73.0;        // orbit radius, metres; >= the bank limit's turn radius
  double start_angle_deg = 0.0;  // bearing of the UAV from the centre at t = 0, deg from north
  ArcDirection direction = ArcDirection::kClockwise;
  double turns = 0.0;       // full circles flown (> 0), or 0 when duration_s is given
  double duration_s = 0.0;  // seconds flown (> 0), or 0 when turns is given
};

// A constant wind (`flight.wind`): the ground track stays the authored path
// at the authored ground speed; the nose points along the air velocity
// v_ground - wind, off the track by the crab angle.
struct WindSpec {
  double north_mps = 0.0;  // wind velocity (where the air goes), NED metres/second
  double east_mps = 0.0;
};

// A small random perturbation of the true attitude (`flight.jitter`): on each
// of yaw, pitch and roll a sum of kJitterTones sinusoids of random frequency
// in (0, bandwidth_hz] and random phase, scaled to sigma_deg rms
// (attitude_jitter.h). A function of time and seed only: deterministic,
// continuous, zero mean.
struct JitterSpec {
  double sigma_deg = 0.0;     // rms per axis, degrees; 0 = no jitter
  double bandwidth_hz = 2.0;  // highest tone frequency, Hz
  std::uint64_t seed = 1;     // the tones' frequencies and phases draw from (seed, axis)
};

struct FlightSpec {
  PathKind path = PathKind::kLine;
  double altitude_m = 45.0;  // height above the NED origin (down = -altitude_m), metres
  double speed_mps = 3.44;   // ground speed, metres per second
  LinePath line;
  ArcPath arc;
  WaypointPath waypoints;
  OrbitPath orbit;
  double bank_limit_deg = 30.0;  // phi_max of the coordinated turns (waypoints, orbit), degrees
  bool bank = false;  // roll = atan(v^2 / (g r)) in turns (coordinated); false = wings level
  WindSpec wind;
  JitterSpec jitter;
};

struct SensorSpec {
  double gps_rate_hz = 4.0;         // GPS samples per second (f_GPS)
  double sigma_horizontal_m = 0.6;  // GPS north and east white noise, 1 sigma, metres
  double sigma_baro_m = 1.5;        // barometric altitude white noise, 1 sigma, metres
  double yaw_bias_deg = 30.0;       // constant AHRS yaw bias (delta psi), degrees
  double sigma_yaw_deg = 5.0;       // AHRS yaw white noise, 1 sigma, degrees
  double sigma_pitch_deg = 5.0;     // AHRS pitch white noise, 1 sigma, degrees
  double sigma_roll_deg = 5.0;      // AHRS roll white noise, 1 sigma, degrees
  double sigma_px = 1.0;            // detected pixel white noise per axis, 1 sigma, pixels
};

struct PointSpec {
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // NED metres
};

// What a target is for (`targets[i].role`; docs/scenario-format.md, "targets").
// primary: the `target:` block, the one of Tables II-V, Monte Carlo and sweeps;
// secondary: geolocated and scored like the primary, reported per target;
// decoy: drawn, detected and reported, never geolocated (a distractor that a
// stack must not take for a target).
enum class TargetRole { kPrimary, kSecondary, kDecoy };
const char* TargetRoleName(TargetRole role);  // "primary", "secondary", "decoy"

// A target that moves (`track:`): along the polyline through `points` at a
// constant ground speed, starting at start_time_s; before that it waits at
// the first point, after the last point it stays there. Position is linear
// in time along each segment (target_track.cpp), so a frame's truth is exact.
struct TargetTrack {
  std::vector<Eigen::Vector3d> points_in_nav;  // NED metres, at least 2, at most kMaxTrackPoints
  double speed_mps = 1.0;                      // along the polyline (3-D length), m/s, > 0
  double start_time_s = 0.0;                   // when it sets off, seconds from the start, >= 0
};

inline constexpr size_t kMaxTrackPoints = 1000;  // targets[i].track.points
inline constexpr size_t kMaxTargets = 64;        // targets: items, the primary not counted

struct TargetSpec {
  std::string name = "target";  // unique among the targets; [A-Za-z0-9_-], at most 64
  TargetRole role = TargetRole::kPrimary;
  int tag_id = -1;  // the world tag (role: target) that marks it; -1 = the only such tag
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // static position, or track start, NED m
  double shot_time_s = 0.0;          // time of the single-shot frame, seconds from the start
  std::optional<TargetTrack> track;  // unset: static at p_in_nav

  bool moves() const { return track.has_value(); }
  // Where the target is at time t_s (p_in_nav when static).
  Eigen::Vector3d PositionAt(double t_s) const;
  // Its ground velocity at t_s, NED m/s (zero when static, waiting or arrived).
  Eigen::Vector3d VelocityAt(double t_s) const;
  // Seconds from start_time_s to the last point (0 when static).
  double TravelTimeS() const;
};

// The noise the estimators assume (`estimator.noise_model`): the sigmas of
// Q_1, Q_2 in eqs (4)-(5) and of the pixel measurement. Each one left unset
// is the sensors' own, so by default the estimators know the true noise.
// Setting one studies a mismatched model; `geoloc budget` pins them all at
// the scenario's values while it turns the simulated sources on one at a
// time, so the estimators weigh the data the same way at every point.
struct NoiseModelSpec {
  std::optional<double> sigma_horizontal_m;  // GPS north and east, 1 sigma, metres
  std::optional<double> sigma_baro_m;        // barometric altitude, 1 sigma, metres
  std::optional<double> sigma_yaw_deg;       // AHRS yaw, 1 sigma, degrees
  std::optional<double> sigma_pitch_deg;     // AHRS pitch, 1 sigma, degrees
  std::optional<double> sigma_roll_deg;      // AHRS roll, 1 sigma, degrees
  std::optional<double> sigma_px;            // detected pixel per axis, 1 sigma, pixels
  // A gimbal's reported pan and tilt, 1 sigma, degrees (camera.gimbal.report's
  // sigma_pan_deg, sigma_tilt_deg); camera.mount: gimbal only.
  std::optional<double> sigma_pan_deg;
  std::optional<double> sigma_tilt_deg;
  // The sensors with every sigma that is set here replaced.
  SensorSpec Applied(const SensorSpec& sensors) const {
    SensorSpec s = sensors;
    s.sigma_horizontal_m = sigma_horizontal_m.value_or(s.sigma_horizontal_m);
    s.sigma_baro_m = sigma_baro_m.value_or(s.sigma_baro_m);
    s.sigma_yaw_deg = sigma_yaw_deg.value_or(s.sigma_yaw_deg);
    s.sigma_pitch_deg = sigma_pitch_deg.value_or(s.sigma_pitch_deg);
    s.sigma_roll_deg = sigma_roll_deg.value_or(s.sigma_roll_deg);
    s.sigma_px = sigma_px.value_or(s.sigma_px);
    return s;
  }
  // The gimbal's angle report with its sigmas replaced where set here.
  GimbalReportSpec AppliedToReport(const GimbalReportSpec& report) const {
    GimbalReportSpec r = report;
    r.sigma_pan_deg = sigma_pan_deg.value_or(r.sigma_pan_deg);
    r.sigma_tilt_deg = sigma_tilt_deg.value_or(r.sigma_tilt_deg);
    return r;
  }
};

struct EstimatorSpec {
  WlsLinearization linearization =
      WlsLinearization::kPaperSingle;    // eq (9) as the paper, or iterated
  int max_wls_iterations = 50;           // cap for the iterated linearisation
  double wls_step_tolerance_deg = 1e-9;  // iterated WLS stops below this yaw step, degrees
  int l1 = 0;                            // eq (10) D_pt = l1 V / f_GPS; 0 = int(N/2) (paper)
  int l2 = 0;                            // eq (12) S_pt = l2 V / f_GPS; 0 = int(N/2)
  OverflightRectification rectification = OverflightRectification::kMountOnly;
  double fixed_point_tolerance_deg = 1e-3;  // eq (16) stops when |step| is below, degrees
  int fixed_point_max_iterations = 30;      // eq (16) iteration cap
  double initial_yaw_bias_deg = 0.0;        // eq (16) delta psi_0, degrees
  double terrain_height_error_m = 0.0;      // terrain baseline: error of the terrain model, metres
  NoiseModelSpec noise_model;               // the noise the estimators assume (default: the true)
  // Which estimators run and are reported (a subset of AllMethods(), in any
  // order; reports keep AllMethods()' order).
  std::vector<std::string> methods = AllMethods();
  // usual: eq (17) with the raw yaw and the true target altitude (Table II);
  // terrain: raw-yaw ray cast onto the terrain model; paper: Sec. III + eqs
  // (17)-(18); joint: joint ML calibration + single shot; joint_fused: joint
  // ML calibration + the target fused over every frame that sees it.
  static std::vector<std::string> AllMethods() {
    return {"usual", "terrain", "paper", "joint", "joint_fused"};
  }
  bool Runs(const std::string& method) const {
    return std::find(methods.begin(), methods.end(), method) != methods.end();
  }
  // Empty when valid; otherwise which estimator.KEY is wrong and how to fix it.
  std::string Check() const;
};

// ---- The rendered world (`world:`) and image formation (`render:`). -------
// Both are optional: a scenario without them is the synthetic (projection
// only) scenario of the paper. docs/scenario-format.md documents the keys;
// docs/renderer.md what the renderer does with them.

enum class GroundKind { kPlane, kGltf, kTiltedPlane, kHeightmap };
enum class TagRole { kGoi, kTarget, kClutter };
enum class RenderOutput { kGrey, kRgb };
enum class RendererBackend { kEmbree, kOsmesa };
// Which pixels of a frame are traced (`render.region`; docs/renderer.md,
// "Tag windows"). kDefault (the key absent) is kFull for `geoloc run` and
// `geoloc render` and kTags for `montecarlo --mode rendered` and `sweep`.
enum class RenderRegion { kDefault, kFull, kTags };
const char* RenderRegionName(RenderRegion region);  // "default", "full", "tags"

// The AprilTag detector of the rendered mode (`detector:`); the families
// come from world.tags. Defaults are AprilTag 3's, but for full resolution.
struct DetectorSpec {
  double quad_decimate = 1.0;       // decimation before quad finding, >= 1 (1 = full resolution)
  double quad_sigma = 0.0;          // Gaussian blur before quad finding, pixels, >= 0
  bool refine_edges = true;         // snap quad edges to strong gradients
  double decode_sharpening = 0.25;  // sharpening of the decoded bits, >= 0
  int max_hamming = 0;              // detections needing more corrected bits are rejected, [0, 3]
  int threads = 1;                  // detector threads; only 1 (see scenario.cpp)
  // Empty when valid; otherwise which detector.KEY is wrong and how to fix it.
  std::string Check() const;
};

struct GroundSpec {
  GroundKind kind = GroundKind::kPlane;
  std::string texture;  // plane: tiled image file, relative to the scenario file ("" = none)
  double texture_size_m = 8.0;  // plane: ground metres covered by one texture tile, metres
  double down_m = 0.0;          // plane: height of the plane, NED down, metres
  std::string gltf;             // gltf: terrain mesh file (glTF 2.0), relative to the scenario file
  double albedo = 1.0;  // plane: multiplies the texture reflectance (or is it), unitless [0, 1]
  // Terrain (scenes/terrain.h; docs/conventions.md, "Terrain"). tilted_plane:
  // down_m at (north_m, east_m), falling by tan(slope_deg) per metre towards
  // aspect_deg. heightmap: `file`, its centre at (north_m, east_m), sample
  // value v at down_m - height_scale_m * v. texture and albedo as for plane.
  double north_m = 0.0;         // tilted_plane: reference point; heightmap: map centre, NED m
  double east_m = 0.0;          // (as north_m), NED metres
  double slope_deg = 0.0;       // tilted_plane: steepest slope, degrees [0, 60]
  double aspect_deg = 0.0;      // tilted_plane: downhill direction, degrees clockwise from north
  std::string file;             // heightmap: 16-bit PNG/TIFF or GeoTIFF, relative to the scenario
  double resolution_m = 0.0;    // heightmap: metres between samples (0 = from the GeoTIFF)
  double height_scale_m = 1.0;  // heightmap: metres of height per sample count, > 0
};

struct TagSpec {
  std::string family = "tag36h11";  // AprilTag family name (any the AprilTag library ships)
  int id = 0;                       // code index within the family, [0, family size)
  double size_m = 1.0;              // edge of the black border square (the detected quad), metres
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // tag centre, NED metres; lies flat, face up
  double yaw_deg = 0.0;  // rotation about down, degrees; 0 = the printed top edge faces north
  TagRole role = TagRole::kClutter;  // goi / target tags must sit at goi / target
  double black_albedo = 0.03;        // reflectance of the black print, unitless [0, 1]
  double white_albedo = 0.8;         // reflectance of the white print, unitless [0, 1]
};

struct ModelSpec {
  std::string gltf;  // glTF 2.0 file, relative to the scenario file
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // where the model origin goes, NED metres
  double yaw_deg = 0.0;  // rotation about down, degrees clockwise from north
  double scale = 1.0;    // uniform scale of the model's metres, unitless
};

struct WorldSpec {
  GroundSpec ground;
  std::vector<TagSpec> tags;
  std::vector<ModelSpec> models;
};

struct SensorNoiseSpec {
  double electrons_at_white =
      0.0;                    // photo-electrons at linear value 1 (Poisson); 0 = no shot noise
  double read_noise_e = 0.0;  // Gaussian read noise, electrons rms (needs electrons_at_white > 0)
};

struct RenderSpec {
  int spp = 4;             // samples per pixel, a square number (1, 4, 9, ...): n x n strata
  std::uint64_t seed = 1;  // sensor noise seed; frame k draws from (seed, k)
  double exposure = 1.0;   // linear gain from radiance to sensor value (1 = full scale), unitless
  double gamma = 1.0;      // encoded = linear^(1/gamma), unitless (1 = linear, machine vision)
  double sun_azimuth_deg = 135.0;   // direction to the sun, degrees clockwise from north
  double sun_elevation_deg = 50.0;  // sun above the horizon, degrees (0, 90]
  double sun_irradiance = 0.8;  // sun irradiance on a surface facing it, unitless (full scale = 1)
  double sky_ambient = 0.35;    // sky irradiance on any surface, unitless
  bool shadows = true;          // sun shadows by occlusion rays
  SensorNoiseSpec noise;
  double exposure_time_s = 0.0;  // shutter open time, seconds (for motion blur)
  bool motion_blur = false;      // spread the samples over the exposure (needs spp > 1)
  RenderOutput output = RenderOutput::kGrey;
  bool depth_exr = false;  // also write camera-z depth, float EXR, metres
  bool id_mask = false;    // also write a 16-bit PNG of 1 + tag index (0 = no tag)
  // full: every pixel; tags: only windows around each tag's projected print,
  // with the margin blur, filter and detector need (docs/renderer.md).
  RenderRegion region = RenderRegion::kDefault;
};

struct Scenario {
  std::string source_path;  // file it was loaded from ("" when built in code)
  std::string name;
  Maneuver maneuver = Maneuver::kOverflight;
  GeodeticOrigin geodetic_origin;
  CameraSpec camera;
  FlightSpec flight;
  SensorSpec sensors;
  PointSpec goi;
  TargetSpec target;  // the primary target (`target:`)
  // Every other target (`targets:`), role secondary or decoy, in file order.
  std::vector<TargetSpec> other_targets;
  EstimatorSpec estimator;
  bool has_world = false;  // the file has a `world:` block
  WorldSpec world;
  RendererBackend renderer = RendererBackend::kEmbree;  // rendered mode's image backend
  DetectorSpec detector;
  bool has_render = false;  // the file has a `render:` block
  RenderSpec render;

  // Empty when valid; otherwise which field is wrong and how to fix it.
  std::string Check() const;
  // The primary target, then other_targets, in order: index 0 is `target`.
  std::vector<const TargetSpec*> AllTargets() const;
  // The key a target's fields are read from: "target" or "targets[i]".
  std::string TargetKey(size_t index_in_all) const;
  // The world.tags index of the tag that marks target `index_in_all` (of
  // AllTargets): the role: target tag with its tag_id, or, for a lone target
  // without one, the only role: target tag. -1 when none.
  int TagOfTarget(size_t index_in_all) const;
};

}  // namespace geoloc::scenes
