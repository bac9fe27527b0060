#pragma once
// A flight dataset (docs/dataset-format.md): recorded (or exported) camera
// frames with their capture times, the navigation log the estimator sees,
// the camera calibration and mount, the AprilTags to find, and optionally
// the truth. ReadDataset loads and checks one before any frame is decoded;
// DatasetWriter writes a simulated rendered flight in the same format
// (`geoloc run --export-dataset`), so that a simulated dataset and a
// recorded one are interchangeable. RecordedObservationSource
// (recorded_source.h) turns a dataset into the pipeline's observations.
//
// Every file is bounded before it is read (the caps below), and every error
// names the file, line and column (or the manifest key) and what would fix
// it, as scenes::InputError.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/camera_calibration_io.h"
#include "geoloc/scenes/dataset_manifest.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

inline constexpr std::uint64_t kMaxFramesCsvBytes = 64ull << 20;       // frames.csv
inline constexpr std::uint64_t kMaxNavigationCsvBytes = 256ull << 20;  // the navigation log
inline constexpr std::size_t kMaxNavigationRecords = 2000000;          // records in the log
// Frames: scenes::kMaxFrames (100,000), the limit of a simulated flight.

// The window over which the ground speed is taken from the track when the
// manifest gives no navigation.speed_mps, s.
inline constexpr double kSpeedWindowS = 5.0;

struct DatasetFrame {
  std::string file;          // as frames.csv names it
  std::string path;          // resolved against the dataset directory
  double time_s = 0.0;       // capture time, s from the log's first record (camera clock)
  double file_time_s = 0.0;  // the time as frames.csv gives it
  std::string where;         // "frames.csv:LINE:1"
};

// How the log gave its position (docs/dataset-format.md).
enum class NavPositionColumns { kWgs84, kNorthEastDown, kNorthEastUp };

struct NavigationLog {
  std::string path;
  NavPositionColumns position = NavPositionColumns::kNorthEastDown;
  bool attitude_in_degrees = true;  // yaw_deg... (else yaw_rad...)
  // Records in time order, NED metres from the dataset's origin, times in s
  // from the first record (time_s - first_record_time_s).
  std::vector<estimator::NavMeasurement> records;
  std::vector<int> lines;  // the file line of each record
  // The gimbal's reported angles of each record (camera.mount: gimbal; the
  // gimbal_pan_deg, gimbal_tilt_deg columns); empty for a fixed mount.
  std::vector<scenes::GimbalAngles> gimbal;
  double first_record_time_s = 0.0;  // time_s of the first record as the file gives it
};

struct Dataset {
  scenes::DatasetManifest manifest;
  std::string frames_path;
  std::vector<DatasetFrame> frames;
  NavigationLog navigation;
  std::string calibration_path;
  scenes::CameraCalibration camera;
  scenes::GeodeticOrigin origin;  // manifest's, or the log's first record (a WGS84 log)
  std::string origin_source;      // "manifest" or "first navigation record"
  scenes::Maneuver maneuver = scenes::Maneuver::kOverflight;
  std::string maneuver_source;  // "manifest", or how the track showed it
  double nav_rate_hz = 0.0;     // manifest's, or 1 / median record interval
  std::string nav_rate_source;
  // manifest's, or the mean ground speed over kSpeedWindowS windows of the
  // records the frames span
  double speed_mps = 0.0;
  std::string speed_source;
  double time_offset_s = 0.0;  // navigation time = frame time + this (DatasetReadOptions)
  int shot_frame = 0;          // the frame nearest manifest.shot_time_s
  // Truth in NED metres from `origin` (manifest.truth; converted from WGS84).
  Eigen::Vector3d goi_in_nav = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_in_nav = Eigen::Vector3d::Zero();
  // The files read, so that no output overwrites one.
  std::vector<std::string> InputPaths() const;
};

struct DatasetReadOptions {
  // Replace the manifest's files (relative to the working directory); ""
  // keeps the manifest's.
  std::string frames_file;
  std::string navigation_file;
  std::string calibration_file;
  std::vector<std::string> overrides;  // "key=value" on the manifest (--set)
  // Navigation time = frame time + time_offset_s: a camera clock that runs
  // 0.25 s late against the log's is corrected by -0.25.
  double time_offset_s = 0.0;
  std::string Check() const;  // empty when valid
};

// `dataset`: a directory holding dataset.yaml, or the manifest itself.
// Reads the manifest, frames.csv, the log and the calibration; reads every
// frame's header (not its pixels) and checks its size against the
// calibration; matches each frame to the log; converts a WGS84 log and
// truth to NED; takes what the manifest leaves out (maneuver, rate, speed)
// from the track. Throws scenes::InputError.
Dataset ReadDataset(const std::string& dataset, const DatasetReadOptions& options = {});

// The dataset as the estimation stage and the outputs read a scenario: the
// camera, mount, noise model, estimator settings, rate, speed, maneuver,
// shot time and (when known) truth. Not a flight to simulate: it has no
// trajectory, and Scenario::Check does not apply to it.
scenes::Scenario ScenarioView(const Dataset& dataset);

// What of the truth a dataset gives (no camera pose: the frames were not
// rendered by us).
TruthKnown TruthKnownOf(const Dataset& dataset);

// The maneuver a track shows: a straight track (its positions spread less
// than 10% as far across their main axis as along it) is an overflight,
// anything else a loiter. `why` says what was measured.
scenes::Maneuver ManeuverFromTrack(const std::vector<estimator::NavMeasurement>& records,
                                   std::string* why);

// ---- Writing (geoloc run --export-dataset) --------------------------------

struct DatasetWriterOptions {
  // The log's position columns: north_m, east_m, down_m (exact: every
  // double reads back the same) or latitude_deg, longitude_deg, height_m
  // (through GeographicLib, about 1e-9 m).
  NavPositionColumns position = NavPositionColumns::kNorthEastDown;
  // yaw_rad, pitch_rad, roll_rad (exact) or yaw_deg, pitch_deg, roll_deg
  // (through the degree conversion, about 1 ulp).
  bool attitude_in_degrees = false;
  std::string Check() const;  // empty when valid
};

class DatasetWriter {
 public:
  // `directory`: an existing, empty directory (the staging directory of
  // --export-dataset). Makes frames/ in it. Throws OutputError.
  DatasetWriter(std::string directory, const DatasetWriterOptions& options = {});

  // frames/frame_NNNNNN.png, and the frame's line of frames.csv.
  // `gimbal_reported`: the frame's reported gimbal angles (camera.mount:
  // gimbal), written into navigation.csv at the log's times.
  void AddFrame(int frame_index, double time_s, const renderer::ImageU8& image,
                const std::optional<scenes::GimbalAngles>& gimbal_reported = std::nullopt);

  // frames.csv, navigation.csv (`navigation`: the log the estimator saw),
  // camera_info.yaml (ROS camera_info) and dataset.yaml from the scenario:
  // mount, noise model, estimator and detector settings, tags, the shot
  // frame, the rate and speed the estimator used, and the truth.
  // `provenance` becomes a comment at the top of dataset.yaml (what wrote
  // it, from which scenario and seed). Throws OutputError.
  void Finish(const scenes::Scenario& scenario, const NavTimeline& navigation,
              const std::string& provenance = "");

 private:
  std::string directory_;
  DatasetWriterOptions options_;
  std::string frames_csv_;
  int frames_ = 0;
  std::vector<std::pair<double, scenes::GimbalAngles>> gimbal_;  // (frame time, reported)
};

}  // namespace geoloc::harness
