#pragma once
// The manifest of a flight dataset, dataset.yaml (docs/dataset-format.md):
// which files hold the frames, the navigation log and the camera
// calibration, how the camera is mounted, which AprilTags mark the GOI and
// the target, the noise model and the estimator settings, and optionally
// the truth to score against. Read with the scenario format's checked YAML
// (unknown keys, wrong types and out-of-range values are errors naming the
// file, line and column and saying what would fix them); the `estimator:`
// and `detector:` blocks are the scenario's, key for key.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

inline constexpr int kDatasetFormatVersion = 1;                 // geoloc_dataset:
inline constexpr std::uint64_t kMaxManifestBytes = 1ull << 20;  // 1 MiB of YAML
inline constexpr std::size_t kMaxDatasetTags = 1000;            // tags:
inline constexpr double kMaxNavGapS = 3600.0;                   // navigation.max_gap_s, s

// A point of the truth: local NED metres from geodetic_origin, or WGS84.
struct DatasetPoint {
  bool geodetic = false;                               // given as latitude/longitude/height
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // NED metres (geodetic = false)
  double latitude_deg = 0.0;                           // WGS84 (geodetic = true)
  double longitude_deg = 0.0;                          // WGS84 (geodetic = true)
  double height_m = 0.0;                               // WGS84 ellipsoidal (geodetic = true)
  std::string where;                                   // "dataset.yaml:LINE:COLUMN"
};

// An AprilTag the detector looks for; the GOI's and the target's by role.
struct DatasetTag {
  std::string family = "tag36h11";  // AprilTag family name
  int id = 0;                       // code index within the family
  double size_m = 0.0;  // edge of the black square, metres; 0 = not given (not used to estimate)
  TagRole role = TagRole::kClutter;
  std::string where;  // "dataset.yaml:LINE:COLUMN" of the tag
};

// What is known for scoring (truth:); absent parts are not scored.
struct DatasetTruth {
  bool has_points = false;  // goi and target (both or neither)
  DatasetPoint goi;
  DatasetPoint target;
  bool has_yaw_bias = false;
  double yaw_bias_deg = 0.0;  // the AHRS's yaw bias delta psi, degrees
  bool has_h = false;
  double h_m = 0.0;  // the GOI's relative altitude, paper sign (< 0 below the UAV), metres
};

struct DatasetManifest {
  std::string path;       // the manifest file as given
  std::string directory;  // the directory the file names are relative to
  int format_version = kDatasetFormatVersion;
  std::string name;

  bool has_maneuver = false;  // maneuver: given; otherwise detected from the track
  Maneuver maneuver = Maneuver::kOverflight;
  bool has_geodetic_origin = false;  // required for a local (north/east) log
  GeodeticOrigin geodetic_origin;
  std::string origin_where;  // of geodetic_origin (or of the document when absent)

  std::string frames_file = "frames.csv";  // relative to `directory`
  std::string frames_where;

  std::string navigation_file = "navigation.csv";  // relative to `directory`
  std::string navigation_where;
  double max_nav_gap_s = 1.0;  // a frame must lie between log records at most this far apart, s
  double nav_rate_hz = 0.0;    // the log's rate for eqs (10), (12); 0 = 1 / median interval
  double speed_mps = 0.0;      // ground speed for eqs (10), (12); 0 = from the track

  std::string calibration_file = "camera_info.yaml";  // relative to `directory`
  std::string calibration_where;
  CameraMountKind mount = CameraMountKind::kForward;
  double depression_deg = 45.0;  // optical axis below the body x-y plane, degrees (beta)
  double azimuth_deg = 0.0;      // mount: fixed: clockwise from body x seen from above, degrees
  double roll_deg = 0.0;         // mount: fixed: about the optical axis, degrees

  double shot_time_s = 0.0;  // the single shot: the frame nearest this frames.csv time, s
  std::string shot_where;

  // The noise model the estimators weight with (1 sigma each); the
  // scenario's sensors: keys and defaults. gps_rate_hz and yaw_bias_deg are
  // not read here (navigation.rate_hz; truth.yaw_bias_deg).
  SensorSpec sensors;
  // sensors.sigma_pan_deg, sigma_tilt_deg: the white noise of a gimbal's
  // reported angles the estimators weight with (camera.mount: gimbal only);
  // the scenario's camera.gimbal.report sigmas. Degrees, 1 sigma.
  GimbalReportSpec gimbal_report;
  EstimatorSpec estimator;  // methods default to paper, joint, joint_fused without truth
  std::string methods_where;
  DetectorSpec detector;
  std::vector<DatasetTag> tags;
  int goi_tag = -1;     // index into tags
  int target_tag = -1;  // index into tags
  DatasetTruth truth;
};

// `overrides` are "path.to.key=value" (the CLI's --set), applied to the YAML
// tree before it is read. Throws InputError naming the file, line and
// column (or the override) and what would fix it.
DatasetManifest LoadDatasetManifest(const std::string& path,
                                    const std::vector<std::string>& overrides = {});
DatasetManifest LoadDatasetManifestFromString(const std::string& yaml_text,
                                              const std::string& source_name,
                                              const std::string& directory,
                                              const std::vector<std::string>& overrides = {});

// `file` (as the manifest names it) relative to the manifest's directory,
// unless absolute.
std::string ResolveDatasetPath(const DatasetManifest& manifest, const std::string& file);

}  // namespace geoloc::scenes
