// DatasetWriter: a simulated rendered flight in the dataset format
// (docs/dataset-format.md), every number with the digits that read back the
// same double, so that `geoloc estimate` on it sees what `geoloc run` saw.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/io/csv_table.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/enum_names.h"
#include "geoloc/scenes/geodetic.h"

namespace geoloc::harness {

using scenes::Wgs84;
namespace {

namespace fs = std::filesystem;

// The shortest text that reads back as the same double.
std::string Exact(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// A YAML double-quoted scalar.
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Methods(const std::vector<std::string>& methods) {
  std::string out = "[";
  for (size_t i = 0; i < methods.size(); ++i) out += (i ? ", " : "") + methods[i];
  return out + "]";
}

// The frames' reported gimbal angles at `time_s`: linear between the frames
// about it (the pan along the shorter arc), held outside; exact at a frame's
// own time, so that a log at the camera's times reads back each frame's.
scenes::GimbalAngles GimbalAtTime(const std::vector<std::pair<double, scenes::GimbalAngles>>& g,
                                  double time_s) {
  const auto next = std::upper_bound(
      g.begin(), g.end(), time_s,
      [](double t, const std::pair<double, scenes::GimbalAngles>& e) { return t < e.first; });
  if (next == g.begin()) return g.front().second;
  if (next == g.end()) return g.back().second;
  const auto& [ta, a] = *(next - 1);
  const auto& [tb, b] = *next;
  const double w = (time_s - ta) / (tb - ta);
  if (w == 0.0) return a;
  return {a.pan_rad + w * geometry::WrapAngle(b.pan_rad - a.pan_rad),
          a.tilt_rad + w * (b.tilt_rad - a.tilt_rad)};
}

std::string NavigationCsv(const NavTimeline& nav, const scenes::Scenario& s,
                          const DatasetWriterOptions& o,
                          const std::vector<std::pair<double, scenes::GimbalAngles>>& gimbal) {
  std::ostringstream os;
  const bool wgs84 = o.position == NavPositionColumns::kWgs84;
  const bool up = o.position == NavPositionColumns::kNorthEastUp;
  os << "# The navigation log the estimator saw (GPS north/east, baro, AHRS with its yaw "
        "bias), docs/dataset-format.md\n";
  os << "time_s,"
     << (wgs84 ? "latitude_deg,longitude_deg,height_m"
               : (up ? "north_m,east_m,up_m" : "north_m,east_m,down_m"));
  os << (o.attitude_in_degrees ? ",yaw_deg,pitch_deg,roll_deg" : ",yaw_rad,pitch_rad,roll_rad");
  os << (gimbal.empty() ? "\n" : ",gimbal_pan_deg,gimbal_tilt_deg\n");
  auto angle = [&](double rad) {
    return Exact(o.attitude_in_degrees ? geometry::RadToDeg(rad) : rad);
  };
  for (const estimator::NavMeasurement& m : nav.samples()) {
    os << Exact(m.time_s) << ',';
    if (wgs84) {
      const Wgs84 w = Wgs84FromNed(s.geodetic_origin, m.p_in_nav);
      os << Exact(w.latitude_deg) << ',' << Exact(w.longitude_deg) << ',' << Exact(w.height_m);
    } else {
      os << Exact(m.p_in_nav.x()) << ',' << Exact(m.p_in_nav.y()) << ','
         << Exact(up ? 0.0 - m.p_in_nav.z() : m.p_in_nav.z());
    }
    os << ',' << angle(m.attitude.yaw_rad) << ',' << angle(m.attitude.pitch_rad) << ','
       << angle(m.attitude.roll_rad);
    if (!gimbal.empty()) {
      const scenes::GimbalAngles g = GimbalAtTime(gimbal, m.time_s);
      os << ',' << Exact(geometry::RadToDeg(g.pan_rad)) << ','
         << Exact(geometry::RadToDeg(g.tilt_rad));
    }
    os << '\n';
  }
  return os.str();
}

std::string Manifest(const scenes::Scenario& s, double shot_time_s, const std::string& provenance) {
  std::ostringstream os;
  if (!provenance.empty()) {
    std::istringstream lines(provenance);
    for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  }
  os << "# A flight dataset: docs/dataset-format.md. geoloc estimate DIR reads it.\n";
  os << "geoloc_dataset: " << scenes::kDatasetFormatVersion << "\n";
  os << "name: " << Quoted(s.name) << "\n";
  os << "maneuver: " << scenes::ManeuverName(s.maneuver) << "\n";
  const scenes::GeodeticOrigin& g = s.geodetic_origin;
  os << "geodetic_origin: {latitude_deg: " << Exact(g.latitude_deg)
     << ", longitude_deg: " << Exact(g.longitude_deg) << ", height_m: " << Exact(g.height_m)
     << "}\n";
  os << "frames: frames.csv\n";
  os << "navigation:\n"
     << "  file: navigation.csv\n"
     << "  max_gap_s: " << Exact(std::max(1.0, 1.5 / s.sensors.gps_rate_hz)) << "\n"
     << "  rate_hz: " << Exact(s.sensors.gps_rate_hz) << "  # the GPS rate of eqs (10), (12)\n"
     << "  speed_mps: " << Exact(s.flight.speed_mps) << "  # the flight's nominal ground speed\n";
  os << "camera:\n"
     << "  calibration: camera_info.yaml\n"
     << "  mount: " << scenes::CameraMountName(s.camera.mount) << "\n";
  if (s.camera.mount == scenes::CameraMountKind::kFixed) {
    os << "  azimuth_deg: " << Exact(s.camera.azimuth_deg) << "\n"
       << "  roll_deg: " << Exact(s.camera.roll_deg) << "\n";
  }
  if (s.camera.mount == scenes::CameraMountKind::kGimbal) {
    os << "  # the gimbal's reported angles: navigation.csv's gimbal_pan_deg, gimbal_tilt_deg\n";
  } else {
    os << "  depression_deg: " << Exact(s.camera.depression_deg) << "\n";
  }
  os << "shot_time_s: " << Exact(shot_time_s) << "\n";
  const scenes::SensorSpec& n = s.sensors;
  os << "sensors: {sigma_horizontal_m: " << Exact(n.sigma_horizontal_m)
     << ", sigma_baro_m: " << Exact(n.sigma_baro_m) << ", sigma_yaw_deg: " << Exact(n.sigma_yaw_deg)
     << ", sigma_pitch_deg: " << Exact(n.sigma_pitch_deg)
     << ", sigma_roll_deg: " << Exact(n.sigma_roll_deg) << ", sigma_px: " << Exact(n.sigma_px);
  if (s.camera.mount == scenes::CameraMountKind::kGimbal) {
    os << ", sigma_pan_deg: " << Exact(s.camera.gimbal.report.sigma_pan_deg)
       << ", sigma_tilt_deg: " << Exact(s.camera.gimbal.report.sigma_tilt_deg);
  }
  os << "}\n";
  const scenes::EstimatorSpec& e = s.estimator;
  os << "estimator:\n"
     << "  linearization: "
     << (e.linearization == scenes::WlsLinearization::kPaperSingle ? "paper_single" : "iterated")
     << "\n"
     << "  max_wls_iterations: " << e.max_wls_iterations << "\n"
     << "  wls_step_tolerance_deg: " << Exact(e.wls_step_tolerance_deg) << "\n"
     << "  l1: " << e.l1 << "\n"
     << "  l2: " << e.l2 << "\n"
     << "  rectification: "
     << (e.rectification == scenes::OverflightRectification::kMountOnly ? "mount_only"
                                                                        : "measured_attitude")
     << "\n"
     << "  fixed_point_tolerance_deg: " << Exact(e.fixed_point_tolerance_deg) << "\n"
     << "  fixed_point_max_iterations: " << e.fixed_point_max_iterations << "\n"
     << "  initial_yaw_bias_deg: " << Exact(e.initial_yaw_bias_deg) << "\n"
     << "  terrain_height_error_m: " << Exact(e.terrain_height_error_m) << "\n"
     << "  methods: " << Methods(e.methods) << "\n";
  const scenes::DetectorSpec& d = s.detector;
  os << "detector: {quad_decimate: " << Exact(d.quad_decimate)
     << ", quad_sigma: " << Exact(d.quad_sigma)
     << ", refine_edges: " << (d.refine_edges ? "true" : "false")
     << ", decode_sharpening: " << Exact(d.decode_sharpening) << ", max_hamming: " << d.max_hamming
     << ", threads: " << d.threads << "}\n";
  os << "tags:\n";
  // A dataset has one target (docs/dataset-format.md): the primary's tag is
  // its role: target; the other targets' tags are written as clutter.
  const int primary_tag = s.TagOfTarget(0);
  for (std::size_t k = 0; k < s.world.tags.size(); ++k) {
    const scenes::TagSpec& t = s.world.tags[k];
    const bool other_target =
        t.role == scenes::TagRole::kTarget && static_cast<int>(k) != primary_tag;
    os << "  - {family: " << Quoted(t.family) << ", id: " << t.id << ", size_m: " << Exact(t.size_m)
       << ", role: " << scenes::TagRoleName(other_target ? scenes::TagRole::kClutter : t.role)
       << "}" << (other_target ? "  # a targets: item's tag (a dataset has one target)" : "")
       << "\n";
  }
  auto point = [](const Eigen::Vector3d& p) {
    return "{north_m: " + Exact(p.x()) + ", east_m: " + Exact(p.y()) + ", down_m: " + Exact(p.z()) +
           "}";
  };
  os << "truth:                  # for scoring only; the estimators never see it\n"
     << "  goi: " << point(s.goi.p_in_nav) << "\n"
     << "  target: " << point(s.target.p_in_nav) << "\n"
     << "  yaw_bias_deg: " << Exact(s.sensors.yaw_bias_deg) << "\n";
  // The flown altitude, which a waypoint flight's own altitudes set (not
  // flight.altitude_m); a climbing flight has no one true h, so none is
  // written and estimate scores no h error (docs/dataset-format.md).
  if (const std::optional<double> h = LevelFlightTrueRelativeAltitudeM(s)) {
    os << "  h_m: " << Exact(*h) << "\n";
  } else {
    os << "  # h_m: none, the flight climbs or descends\n";
  }
  return os.str();
}

}  // namespace

std::string DatasetWriterOptions::Check() const { return ""; }

DatasetWriter::DatasetWriter(std::string directory, const DatasetWriterOptions& options)
    : directory_(std::move(directory)), options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) throw OutputError(bad);
  std::error_code ec;
  fs::create_directories(fs::path(directory_) / "frames", ec);
  if (ec) {
    throw OutputError("cannot make " + (fs::path(directory_) / "frames").string() + ": " +
                      ec.message());
  }
  frames_csv_ =
      "# The camera frames and their capture times, docs/dataset-format.md\nfile,time_s\n";
}

void DatasetWriter::AddFrame(int frame_index, double time_s, const renderer::ImageU8& image,
                             const std::optional<scenes::GimbalAngles>& gimbal_reported) {
  if (gimbal_reported) gimbal_.emplace_back(time_s, *gimbal_reported);
  char name[40];
  std::snprintf(name, sizeof name, "frames/frame_%06d.png", frame_index);
  try {
    renderer::WritePng((fs::path(directory_) / name).string(), image);
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
  frames_csv_ += csv::Field(name) + "," + Exact(time_s) + "\n";
  ++frames_;
}

void DatasetWriter::Finish(const scenes::Scenario& scenario, const NavTimeline& navigation,
                           const std::string& provenance) {
  // The frame geoloc run takes for the single shot (CollectObservations),
  // written as its exact time so that the nearest frame is the same one.
  const int shot = ShotFrame(scenario, scenario.target.shot_time_s);
  const double shot_time_s = scenes::FrameTime(scenario, shot);
  const fs::path dir(directory_);
  StagedFile((dir / "frames.csv").string(), "--export-dataset").Commit(frames_csv_);
  StagedFile((dir / "navigation.csv").string(), "--export-dataset")
      .Commit(NavigationCsv(navigation, scenario, options_, gimbal_));
  StagedFile((dir / "camera_info.yaml").string(), "--export-dataset")
      .Commit(scenes::FormatRosCameraInfo(scenario.camera.intrinsics, scenario.name));
  StagedFile((dir / "dataset.yaml").string(), "--export-dataset")
      .Commit(Manifest(scenario, shot_time_s, provenance));
}

}  // namespace geoloc::harness
