// ReadDataset (docs/dataset-format.md): the manifest, frames.csv, the
// navigation log and the calibration, checked against each other before a
// single frame is decoded.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "dataset_reader_internal.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/io/csv_table.h"
#include "geoloc/scenes/geodetic.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {

using scenes::Wgs84;
namespace {

namespace fs = std::filesystem;
using dataset_internal::Num;
using dataset_internal::OneOf;
using dataset_internal::ReadNavigation;
using scenes::InputError;

std::string DirectoryOf(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : ".";
}

// A file named in the manifest (relative to its directory) or by a flag
// (as given, relative to the working directory).
std::string Resolve(const scenes::DatasetManifest& m, const std::string& from_manifest,
                    const std::string& from_flag) {
  return from_flag.empty() ? scenes::ResolveDatasetPath(m, from_manifest) : from_flag;
}

// ---- frames.csv -----------------------------------------------------------

std::vector<DatasetFrame> ReadFrames(const std::string& path) {
  const std::string text = scenes::ReadInputFile(path, kMaxFramesCsvBytes, "frame list");
  const csv::Table t =
      csv::Parse(text, path, static_cast<std::size_t>(scenes::kMaxFrames), "frame list");
  const int file = OneOf(t, {"file"}, "the image file of the frame");
  const int time = OneOf(t, {"time_s"}, "the frame's capture time in seconds");
  if (t.rows.empty()) {
    throw InputError(t.Where(t.header_line + 1, 1) + ": the frame list has a header but no frames");
  }
  const std::string dir = DirectoryOf(path);
  std::vector<DatasetFrame> frames;
  frames.reserve(t.rows.size());
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const csv::Row& row = t.rows[r];
    DatasetFrame f;
    f.file = row.cells[file].text;
    f.where = t.Where(row, file);
    if (f.file.empty()) throw InputError(f.where + ": file: empty; name the frame's image file");
    const fs::path p(f.file);
    f.path = p.is_absolute() ? f.file : (fs::path(dir) / p).lexically_normal().string();
    f.file_time_s = csv::Number(t, row, time);
    if (r > 0 && !(f.file_time_s > frames.back().file_time_s)) {
      throw InputError(t.Where(row, time) + ": time_s " + Num(f.file_time_s) +
                       (f.file_time_s == frames.back().file_time_s ? " repeats" : " is before") +
                       " the previous frame's " + Num(frames.back().file_time_s) + " (" +
                       frames.back().where +
                       "): time runs backwards; list the frames in capture order");
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// ---- matching, and what the track shows -------------------------------------

// Every frame's navigation time within the log, between records at most
// max_gap_s apart.
void MatchFrames(const Dataset& d) {
  const std::vector<estimator::NavMeasurement>& nav = d.navigation.records;
  const std::vector<int>& lines = d.navigation.lines;
  const double t0 = d.navigation.first_record_time_s;
  for (const DatasetFrame& f : d.frames) {
    const double t = f.time_s + d.time_offset_s;
    const std::string at =
        f.where + ": frame " + f.file + " at time_s " + Num(f.file_time_s) +
        (d.time_offset_s == 0.0 ? ""
                                : " (navigation time " + Num(t + t0) + " with --time-offset " +
                                      Num(d.time_offset_s) + ")");
    if (t < nav.front().time_s || t > nav.back().time_s) {
      throw InputError(at + " has no navigation record near it: " + d.navigation.path +
                       " spans time_s " + Num(nav.front().time_s + t0) + " to " +
                       Num(nav.back().time_s + t0) + " (lines " + std::to_string(lines.front()) +
                       " to " + std::to_string(lines.back()) +
                       "); the frame and the log must share one clock (--time-offset shifts the "
                       "camera's), or drop the frame from the frame list");
    }
    const auto hi = std::lower_bound(
        nav.begin(), nav.end(), t,
        [](const estimator::NavMeasurement& s, double time) { return s.time_s < time; });
    if (hi == nav.begin() || hi->time_s == t) continue;  // on a record
    const auto lo = hi - 1;
    const double gap = hi->time_s - lo->time_s;
    if (gap > d.manifest.max_nav_gap_s) {
      const size_t i = static_cast<size_t>(lo - nav.begin());
      throw InputError(at + " has no navigation record near it: the records around it (" +
                       d.navigation.path + " lines " + std::to_string(lines[i]) + " and " +
                       std::to_string(lines[i + 1]) + ", time_s " + Num(lo->time_s + t0) + " and " +
                       Num(hi->time_s + t0) + ") are " + Num(gap) +
                       " s apart, over navigation.max_gap_s " + Num(d.manifest.max_nav_gap_s) +
                       " s; fill the gap in the log, drop the frame, or raise max_gap_s");
    }
  }
}

void CheckFrameSizes(const Dataset& d) {
  const scenes::CameraIntrinsics& k = d.camera.intrinsics;
  for (const DatasetFrame& f : d.frames) {
    renderer::ImageFileInfo info;
    try {
      info = renderer::ReadImageInfo(f.path);
    } catch (const InputError& e) {
      throw InputError(f.where + ": frame " + f.file + ": " + e.what());
    }
    if (info.width != k.width_px || info.height != k.height_px) {
      throw InputError(f.where + ": frame " + f.file + " is " + std::to_string(info.width) + " x " +
                       std::to_string(info.height) + " pixels, but the calibration " +
                       d.camera.size_where + " is for " + std::to_string(k.width_px) + " x " +
                       std::to_string(k.height_px) +
                       " (image_width x image_height); give the calibration of the camera at "
                       "the resolution the frames were recorded (a calibration does not scale "
                       "with a resized image unless K is scaled too)");
    }
  }
}

double MedianInterval(const std::vector<estimator::NavMeasurement>& nav) {
  std::vector<double> dt;
  dt.reserve(nav.size());
  for (size_t i = 1; i < nav.size(); ++i) dt.push_back(nav[i].time_s - nav[i - 1].time_s);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

// Mean |p(t + W) - p(t)| / W over the log (horizontal), W = kSpeedWindowS or
// the whole log when it is shorter.
double TrackSpeed(const std::vector<estimator::NavMeasurement>& nav) {
  const double span = nav.back().time_s - nav.front().time_s;
  const double window = std::min(kSpeedWindowS, span);
  double sum = 0.0;
  int n = 0;
  size_t j = 0;
  for (size_t i = 0; i < nav.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < nav.size() && nav[j].time_s - nav[i].time_s < window) ++j;
    if (j >= nav.size()) break;
    sum += (nav[j].p_in_nav - nav[i].p_in_nav).head<2>().norm() / (nav[j].time_s - nav[i].time_s);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace

std::string DatasetReadOptions::Check() const {
  if (!std::isfinite(time_offset_s) || std::abs(time_offset_s) > 3600.0) {
    return "DatasetReadOptions.time_offset_s must be finite, within 3600 s (got " +
           Num(time_offset_s) + ")";
  }
  return "";
}

std::vector<std::string> Dataset::InputPaths() const {
  std::vector<std::string> paths = {manifest.path, frames_path, navigation.path, calibration_path};
  for (const DatasetFrame& f : frames) paths.push_back(f.path);
  return paths;
}

scenes::Maneuver ManeuverFromTrack(const std::vector<estimator::NavMeasurement>& records,
                                   std::string* why) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const estimator::NavMeasurement& r : records) mean += r.p_in_nav.head<2>();
  mean /= std::max<size_t>(1, records.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const estimator::NavMeasurement& r : records) {
    const Eigen::Vector2d d = r.p_in_nav.head<2>() - mean;
    scatter += d * d.transpose();
  }
  scatter /= std::max<size_t>(1, records.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const double along = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  const double across = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  const bool straight = across < 0.1 * along;
  if (why) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "from the track: its positions spread %.4g m (rms) along their main axis and "
                  "%.3g m across, %s",
                  along, across, straight ? "a straight line" : "a turn");
    *why = buf;
  }
  return straight ? scenes::Maneuver::kOverflight : scenes::Maneuver::kLoiter;
}

Dataset ReadDataset(const std::string& dataset, const DatasetReadOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw InputError(bad);
  const std::string manifest_path =
      fs::is_directory(dataset) ? (fs::path(dataset) / "dataset.yaml").string() : dataset;
  Dataset d;
  d.manifest = scenes::LoadDatasetManifest(manifest_path, options.overrides);
  const scenes::DatasetManifest& m = d.manifest;
  d.time_offset_s = options.time_offset_s;
  d.calibration_path = Resolve(m, m.calibration_file, options.calibration_file);
  d.navigation.path = Resolve(m, m.navigation_file, options.navigation_file);
  d.frames_path = Resolve(m, m.frames_file, options.frames_file);

  d.camera = scenes::ReadCameraCalibration(d.calibration_path);

  bool geodetic = false;
  std::vector<Wgs84> wgs84;
  const std::string nav_path = d.navigation.path;
  d.navigation =
      ReadNavigation(nav_path, m.mount == scenes::CameraMountKind::kGimbal, &geodetic, &wgs84);
  if (m.has_geodetic_origin) {
    d.origin = m.geodetic_origin;
    d.origin_source = "manifest";
  } else if (geodetic) {
    d.origin = {wgs84.front().latitude_deg, wgs84.front().longitude_deg, wgs84.front().height_m};
    d.origin_source = "first navigation record";
  } else {
    throw InputError(m.origin_where + ": the navigation log " + nav_path +
                     " gives north/east metres, and the manifest has no geodetic_origin "
                     "{latitude_deg, longitude_deg, height_m} they are measured from; add it");
  }
  if (geodetic) {
    for (size_t i = 0; i < wgs84.size(); ++i) {
      d.navigation.records[i].p_in_nav = NedFromWgs84(d.origin, wgs84[i]);
    }
  }
  // Times from the log's first record: the same for both files, and small
  // enough for every output's digits however the log counts its seconds.
  const double t0 = d.navigation.records.front().time_s;
  d.navigation.first_record_time_s = t0;
  for (estimator::NavMeasurement& r : d.navigation.records) r.time_s -= t0;

  d.frames = ReadFrames(d.frames_path);
  for (DatasetFrame& f : d.frames) f.time_s = f.file_time_s - t0;
  MatchFrames(d);
  CheckFrameSizes(d);

  // The single shot: the frame nearest shot_time_s (the later on a tie, as
  // geometry::NearestSample rounds a scenario's).
  const double shot = m.shot_time_s - t0;
  if (shot < d.frames.front().time_s || shot > d.frames.back().time_s) {
    throw InputError(m.shot_where + ": shot_time_s " + Num(m.shot_time_s) +
                     " is outside the frames, time_s " + Num(d.frames.front().file_time_s) +
                     " to " + Num(d.frames.back().file_time_s) + " (" + d.frames_path +
                     "); give the time of a frame that shows the target");
  }
  for (size_t k = 0; k < d.frames.size(); ++k) {
    if (std::abs(d.frames[k].time_s - shot) <= std::abs(d.frames[d.shot_frame].time_s - shot)) {
      d.shot_frame = static_cast<int>(k);
    }
  }

  // What the manifest leaves out, from the log: the maneuver and the speed
  // over the records the frames span (not the take-off or the landing), the
  // rate over all of them.
  std::vector<estimator::NavMeasurement> span;
  for (const estimator::NavMeasurement& r : d.navigation.records) {
    const double t = r.time_s - d.time_offset_s;
    if (t >= d.frames.front().time_s && t <= d.frames.back().time_s) span.push_back(r);
  }
  if (span.size() < 2) span = d.navigation.records;
  if (m.has_maneuver) {
    d.maneuver = m.maneuver;
    d.maneuver_source = "manifest";
  } else {
    d.maneuver = ManeuverFromTrack(span, &d.maneuver_source);
  }
  if (d.navigation.records.size() < 2 && (m.nav_rate_hz == 0.0 || m.speed_mps == 0.0)) {
    throw InputError(d.navigation.path +
                     ": one navigation record: the rate and the ground speed cannot be taken "
                     "from it; give navigation.rate_hz and navigation.speed_mps in " +
                     m.path);
  }
  if (m.nav_rate_hz > 0.0) {
    d.nav_rate_hz = m.nav_rate_hz;
    d.nav_rate_source = "manifest";
  } else {
    d.nav_rate_hz = 1.0 / MedianInterval(d.navigation.records);
    d.nav_rate_source = "1 / median record interval";
  }
  if (m.speed_mps > 0.0) {
    d.speed_mps = m.speed_mps;
    d.speed_source = "manifest";
  } else {
    d.speed_mps = TrackSpeed(span);
    d.speed_source = "mean over " + Num(kSpeedWindowS) + " s windows of the track the frames span";
    if (!(d.speed_mps > 0.0 && d.speed_mps <= scenes::kMaxSpeedMps)) {
      throw InputError(d.navigation.path + ": the track's ground speed is " + Num(d.speed_mps) +
                       " m/s, outside (0, " + Num(scenes::kMaxSpeedMps) +
                       "]; the UAV must move for the calibration (eqs (10)-(14)); give "
                       "navigation.speed_mps in " +
                       m.path + " if the track misleads");
    }
  }

  if (m.truth.has_points) {
    auto ned = [&](const scenes::DatasetPoint& p) {
      return p.geodetic ? NedFromWgs84(d.origin, Wgs84{p.latitude_deg, p.longitude_deg, p.height_m})
                        : p.p_in_nav;
    };
    d.goi_in_nav = ned(m.truth.goi);
    d.target_in_nav = ned(m.truth.target);
  }
  return d;
}

TruthKnown TruthKnownOf(const Dataset& d) {
  TruthKnown k;
  k.camera_pose = false;
  k.points = d.manifest.truth.has_points;
  k.yaw_bias = d.manifest.truth.has_yaw_bias;
  k.h = d.manifest.truth.has_h;
  return k;
}

scenes::Scenario ScenarioView(const Dataset& d) {
  const scenes::DatasetManifest& m = d.manifest;
  scenes::Scenario s;
  s.source_path = m.path;
  s.name = m.name.empty() ? fs::path(m.directory).filename().string() : m.name;
  s.maneuver = d.maneuver;
  s.geodetic_origin = d.origin;
  s.camera.mount = m.mount;
  s.camera.depression_deg = m.depression_deg;
  s.camera.azimuth_deg = m.azimuth_deg;
  s.camera.roll_deg = m.roll_deg;
  s.camera.gimbal.report = m.gimbal_report;  // only its sigmas: what the estimators weight with
  s.camera.intrinsics = d.camera.intrinsics;
  if (d.frames.size() >= 2) {
    s.camera.frame_rate_hz =
        (d.frames.size() - 1) / (d.frames.back().time_s - d.frames.front().time_s);
  }
  s.sensors = m.sensors;
  s.sensors.gps_rate_hz = d.nav_rate_hz;
  s.sensors.yaw_bias_deg = m.truth.yaw_bias_deg;
  s.flight.speed_mps = d.speed_mps;
  s.goi.p_in_nav = d.goi_in_nav;
  s.target.p_in_nav = d.target_in_nav;
  s.target.shot_time_s = d.frames[d.shot_frame].time_s;
  // The scoring's truth of h is -altitude - goi down (a scenario flies level).
  s.flight.altitude_m = -m.truth.h_m - d.goi_in_nav.z();
  s.estimator = m.estimator;
  s.detector = m.detector;
  return s;
}

}  // namespace geoloc::harness
