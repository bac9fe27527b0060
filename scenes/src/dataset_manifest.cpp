// The reader of dataset.yaml (docs/dataset-format.md): the keys of each
// block, which are required, and the checks of their values, each failing
// at the key's line and column.
#include "geoloc/scenes/dataset_manifest.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "checked_yaml.h"
#include "geoloc/scenes/message_number.h"
#include "scenario_blocks.h"

namespace geoloc::scenes {
namespace {

using checked_yaml::Block;
using checked_yaml::Context;
using checked_yaml::Describe;

std::string Num(double value) { return MessageNumber(value, 10); }

// A number that must be finite and in [lo, hi] (or (lo, hi] when `open_lo`).
void Range(const Block& b, const std::string& key, double value, double lo, double hi, bool open_lo,
           const std::string& unit, const std::string& why = "") {
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  b.Fail(key, b.PathOf(key) + " must be in " + (open_lo ? "(" : "[") + Num(lo) + ", " + Num(hi) +
                  "]" + (unit.empty() ? "" : " " + unit) + " (got " + Num(value) + ")" +
                  (why.empty() ? "" : "; " + why));
}

// A failed EstimatorSpec / DetectorSpec check, at the key its message names
// ("estimator.l1 must be ...").
[[noreturn]] void FailAtNamedKey(const Block& b, const std::string& prefix,
                                 const std::string& message) {
  std::string key = message.substr(0, message.find(' '));
  if (key.rfind(prefix, 0) == 0) key = key.substr(prefix.size());
  b.Fail(key, message);
}

DatasetPoint ReadPoint(const Block& parent, const std::string& key) {
  const Block p = parent.Child(
      key, {"north_m", "east_m", "down_m", "latitude_deg", "longitude_deg", "height_m"});
  DatasetPoint point;
  point.where = parent.WhereIs(key);
  const bool ned = p.Has("north_m") || p.Has("east_m") || p.Has("down_m");
  const bool wgs84 = p.Has("latitude_deg") || p.Has("longitude_deg") || p.Has("height_m");
  if (ned == wgs84) {
    parent.Fail(key, parent.PathOf(key) +
                         ": give either north_m, east_m, down_m (NED metres from "
                         "geodetic_origin) or latitude_deg, longitude_deg, height_m (WGS84, "
                         "ellipsoidal height)" +
                         (ned ? ", not both" : ""));
  }
  if (ned) {
    for (const char* k : {"north_m", "east_m", "down_m"}) p.Require(k);
    ReadNedPoint(p, &point.p_in_nav);
    for (int i = 0; i < 3; ++i) {
      const char* k = i == 0 ? "north_m" : (i == 1 ? "east_m" : "down_m");
      Range(p, k, point.p_in_nav[i], -1e7, 1e7, false, "m");
    }
  } else {
    point.geodetic = true;
    for (const char* k : {"latitude_deg", "longitude_deg", "height_m"}) p.Require(k);
    p.Double("latitude_deg", &point.latitude_deg);
    p.Double("longitude_deg", &point.longitude_deg);
    p.Double("height_m", &point.height_m);
    Range(p, "latitude_deg", point.latitude_deg, -90, 90, false, "deg");
    Range(p, "longitude_deg", point.longitude_deg, -180, 180, false, "deg");
    Range(p, "height_m", point.height_m, -1e5, 1e5, false, "m");
  }
  return point;
}

void ReadTags(const Block& top, DatasetManifest* m) {
  top.Require("tags", " (the AprilTags that mark the GOI and the target)");
  top.MaxItems("tags", kMaxDatasetTags);
  const std::vector<Block> items = top.Items("tags", {"family", "id", "size_m", "role"});
  for (size_t i = 0; i < items.size(); ++i) {
    const Block& t = items[i];
    DatasetTag tag;
    t.String("family", &tag.family);
    t.Require("id");
    t.Int("id", &tag.id);
    t.Double("size_m", &tag.size_m);
    t.Enum("role", TagRoleNames(), &tag.role);
    tag.where = t.WhereIs("id");
    if (tag.family.empty()) t.Fail("family", t.PathOf("family") + " must name an AprilTag family");
    if (tag.id < 0)
      t.Fail("id", t.PathOf("id") + " must be >= 0 (got " + std::to_string(tag.id) + ")");
    if (t.Has("size_m")) Range(t, "size_m", tag.size_m, 0, 1000, true, "m");
    for (const DatasetTag& other : m->tags) {
      if (other.family == tag.family && other.id == tag.id) {
        t.Fail("id", t.PathOf("id") + ": " + tag.family + " id " + std::to_string(tag.id) +
                         " is listed twice (first at " + other.where + ")");
      }
    }
    int* slot = tag.role == TagRole::kGoi
                    ? &m->goi_tag
                    : (tag.role == TagRole::kTarget ? &m->target_tag : nullptr);
    if (slot && *slot >= 0) {
      t.Fail("role", t.PathOf("role") + ": a second tag with role " + TagRoleName(tag.role) +
                         " (the first is at " + m->tags[*slot].where + "); one tag marks each");
    }
    if (slot) *slot = static_cast<int>(m->tags.size());
    m->tags.push_back(tag);
  }
  if (m->goi_tag < 0 || m->target_tag < 0) {
    top.Fail("tags", std::string("tags: no tag has role: ") +
                         TagRoleName(m->goi_tag < 0 ? TagRole::kGoi : TagRole::kTarget) +
                         "; give the GOI's tag role: goi and the target's role: target");
  }
}

// geodetic_origin, when given (each coordinate in its range).
void ReadOrigin(const Block& top, DatasetManifest* m) {
  if (top.Has("geodetic_origin")) {
    m->has_geodetic_origin = true;
    const Block g = top.Child("geodetic_origin", {"latitude_deg", "longitude_deg", "height_m"});
    for (const char* k : {"latitude_deg", "longitude_deg", "height_m"}) g.Require(k);
    g.Double("latitude_deg", &m->geodetic_origin.latitude_deg);
    g.Double("longitude_deg", &m->geodetic_origin.longitude_deg);
    g.Double("height_m", &m->geodetic_origin.height_m);
    Range(g, "latitude_deg", m->geodetic_origin.latitude_deg, -90, 90, false, "deg");
    Range(g, "longitude_deg", m->geodetic_origin.longitude_deg, -180, 180, false, "deg");
    Range(g, "height_m", m->geodetic_origin.height_m, -1e5, 1e5, false, "m");
  }
}

// navigation: the log's file, its largest gap, and the optional record
// rate and ground speed; where the file is named (the block, or `navigation`).
void ReadNavigationBlock(const Block& top, DatasetManifest* m) {
  if (top.Has("navigation")) {
    const Block n = top.Child("navigation", {"file", "max_gap_s", "rate_hz", "speed_mps"});
    n.String("file", &m->navigation_file);
    m->navigation_where = n.WhereIs("file");
    n.Double("max_gap_s", &m->max_nav_gap_s);
    Range(n, "max_gap_s", m->max_nav_gap_s, 0, kMaxNavGapS, true, "s");
    if (n.Has("rate_hz")) {
      n.Double("rate_hz", &m->nav_rate_hz);
      Range(n, "rate_hz", m->nav_rate_hz, 0, kMaxRateHz, true, "Hz", "the log's record rate");
    }
    if (n.Has("speed_mps")) {
      n.Double("speed_mps", &m->speed_mps);
      Range(n, "speed_mps", m->speed_mps, 0, kMaxSpeedMps, true, "m/s", "the UAV's ground speed");
    }
  } else {
    m->navigation_where = top.WhereIs("navigation");
  }
}

// camera (required): the calibration file and the mount, with only the
// keys that mount takes (docs/scenario-format.md, `camera`).
void ReadCameraBlock(const Block& top, DatasetManifest* m) {
  top.Require("camera", " (the calibration file and the mount)");
  const Block c =
      top.Child("camera", {"calibration", "mount", "depression_deg", "azimuth_deg", "roll_deg"});
  c.String("calibration", &m->calibration_file);
  m->calibration_where = c.WhereIs("calibration");
  c.Require("mount", " (forward, side, fixed or gimbal)");
  c.Enum("mount", CameraMountNames(), &m->mount);
  // As the scenario's camera (docs/scenario-format.md, `camera`).
  for (const char* key : {"azimuth_deg", "roll_deg"}) {
    if (m->mount != CameraMountKind::kFixed && c.Has(key)) {
      c.Fail(key, c.PathOf(key) +
                      " is only used with mount: fixed (forward and side are the "
                      "fixed mount at azimuth 0 and 90 deg); set mount: fixed or "
                      "remove it");
    }
  }
  c.Double("azimuth_deg", &m->azimuth_deg);
  c.Double("roll_deg", &m->roll_deg);
  if (!(std::isfinite(m->azimuth_deg) && std::fabs(m->azimuth_deg) <= 360.0)) {
    c.Fail("azimuth_deg",
           "camera.azimuth_deg must be in [-360, 360] degrees (got " + Num(m->azimuth_deg) + ")");
  }
  if (!(std::isfinite(m->roll_deg) && std::fabs(m->roll_deg) <= 180.0)) {
    c.Fail("roll_deg",
           "camera.roll_deg must be in [-180, 180] degrees (got " + Num(m->roll_deg) + ")");
  }
  if (m->mount == CameraMountKind::kGimbal) {
    // The mount of each frame: the log's gimbal_pan_deg, gimbal_tilt_deg.
    if (c.Has("depression_deg")) {
      c.Fail("depression_deg",
             "camera.depression_deg is for a fixed mount; a gimbal's angles "
             "are the navigation log's gimbal_pan_deg and gimbal_tilt_deg "
             "columns: remove it");
    }
  } else {
    c.Require("depression_deg", " (the optical axis below the body x-y plane, degrees)");
  }
  c.Double("depression_deg", &m->depression_deg);
  if (!(m->depression_deg >= 0.0 && m->depression_deg < 90.0)) {
    c.Fail("depression_deg",
           "camera.depression_deg must be in [0, 90) degrees (got " + Num(m->depression_deg) + ")");
  }
}

// sensors, when given: the sensors' noise sigmas; a gimbal's report
// noise only with camera.mount: gimbal (read first).
void ReadSensorsBlock(const Block& top, DatasetManifest* m) {
  if (top.Has("sensors")) {
    const Block s = top.Child(
        "sensors", {"sigma_horizontal_m", "sigma_baro_m", "sigma_yaw_deg", "sigma_pitch_deg",
                    "sigma_roll_deg", "sigma_px", "sigma_pan_deg", "sigma_tilt_deg"});
    const std::pair<const char*, double*> sigmas[] = {
        {"sigma_horizontal_m", &m->sensors.sigma_horizontal_m},
        {"sigma_baro_m", &m->sensors.sigma_baro_m},
        {"sigma_yaw_deg", &m->sensors.sigma_yaw_deg},
        {"sigma_pitch_deg", &m->sensors.sigma_pitch_deg},
        {"sigma_roll_deg", &m->sensors.sigma_roll_deg},
        {"sigma_px", &m->sensors.sigma_px}};
    for (const auto& [key, value] : sigmas) {
      s.Double(key, value);
      Range(s, key, *value, 0, 1e6, false, "");
    }
    // A gimbal's reported angles' noise (docs/conventions.md, "Gimbal"):
    // only a gimbal's frames have reported angles.
    const std::pair<const char*, double*> gimbal_sigmas[] = {
        {"sigma_pan_deg", &m->gimbal_report.sigma_pan_deg},
        {"sigma_tilt_deg", &m->gimbal_report.sigma_tilt_deg}};
    for (const auto& [key, value] : gimbal_sigmas) {
      if (!s.Has(key)) continue;
      if (m->mount != CameraMountKind::kGimbal) {
        s.Fail(key, s.PathOf(key) +
                        " is the noise of a gimbal's reported angle, but camera.mount is not "
                        "gimbal; remove it or set camera.mount: gimbal");
      }
      s.Double(key, value);
      Range(s, key, *value, 0, 30, false, "deg");
    }
  }
}

// truth, when given: the GOI and target together, the yaw bias, h.
void ReadTruthBlock(const Block& top, DatasetManifest* m) {
  if (top.Has("truth")) {
    const Block t = top.Child("truth", {"goi", "target", "yaw_bias_deg", "h_m"});
    if (t.Has("goi") != t.Has("target")) {
      t.Fail(t.Has("goi") ? "goi" : "target",
             "truth: give both goi and target (their positions are scored together)");
    }
    if (t.Has("goi")) {
      m->truth.has_points = true;
      m->truth.goi = ReadPoint(t, "goi");
      m->truth.target = ReadPoint(t, "target");
    }
    if (t.Has("yaw_bias_deg")) {
      m->truth.has_yaw_bias = true;
      t.Double("yaw_bias_deg", &m->truth.yaw_bias_deg);
      Range(t, "yaw_bias_deg", m->truth.yaw_bias_deg, -360, 360, false, "deg");
    }
    if (t.Has("h_m")) {
      m->truth.has_h = true;
      t.Double("h_m", &m->truth.h_m);
      Range(t, "h_m", m->truth.h_m, -kMaxAltitudeM, kMaxAltitudeM, false, "m");
    }
  }
}

// estimator and detector, when given; without the target's truth the
// baselines (usual, terrain) are refused. Reads the truth first.
void ReadEstimatorAndDetector(const Block& top, DatasetManifest* m) {
  // Without the target's truth the baselines (which take its altitude) cannot run.
  if (!m->truth.has_points) m->estimator.methods = {"paper", "joint", "joint_fused"};
  m->methods_where = top.WhereIs("estimator");
  if (top.Has("estimator")) {
    const Block e = top.Child("estimator", EstimatorKeys());
    ReadEstimatorBlock(e, &m->estimator);
    if (const std::string bad = m->estimator.Check(); !bad.empty()) {
      FailAtNamedKey(e, "estimator.", bad);
    }
    m->methods_where = e.WhereIs("methods");
    for (const char* baseline : {"usual", "terrain"}) {
      if (m->estimator.Runs(baseline) && !m->truth.has_points) {
        e.Fail("methods", std::string("estimator.methods: ") + baseline +
                              " takes the target's true altitude, and the dataset has no "
                              "truth: (goi and target); remove it or add the truth");
      }
    }
  }
  if (top.Has("detector")) {
    const Block d = top.Child("detector", DetectorKeys());
    ReadDetectorBlock(d, &m->detector);
    if (const std::string bad = m->detector.Check(); !bad.empty()) {
      FailAtNamedKey(d, "detector.", bad);
    }
  }
}

DatasetManifest Read(const Context& ctx, const YAML::Node& root, DatasetManifest m) {
  if (!root.IsMap()) {
    ctx.Fail("", root.Mark(), "expected a map of dataset keys at top level, got " + Describe(root));
  }
  const Block top(ctx, root, "", root.Mark(),
                  {"geoloc_dataset", "name", "maneuver", "geodetic_origin", "frames", "navigation",
                   "camera", "shot_time_s", "sensors", "estimator", "detector", "tags", "truth"});
  top.Require("geoloc_dataset", " (the format version, 1)");
  top.Int("geoloc_dataset", &m.format_version);
  if (m.format_version != kDatasetFormatVersion) {
    top.Fail("geoloc_dataset", "geoloc_dataset: format version " +
                                   std::to_string(m.format_version) + "; this geoloc reads " +
                                   std::to_string(kDatasetFormatVersion));
  }
  top.String("name", &m.name);
  if (top.Has("maneuver")) {
    m.has_maneuver = true;
    top.Enum("maneuver", ManeuverNames(), &m.maneuver);
  }
  m.origin_where = top.WhereIs("geodetic_origin");
  ReadOrigin(top, &m);
  top.String("frames", &m.frames_file);
  m.frames_where = top.WhereIs("frames");

  ReadNavigationBlock(top, &m);
  ReadCameraBlock(top, &m);
  top.Require("shot_time_s", " (the single shot: the frame nearest this frames.csv time)");
  top.Double("shot_time_s", &m.shot_time_s);
  m.shot_where = top.WhereIs("shot_time_s");
  if (!std::isfinite(m.shot_time_s)) top.Fail("shot_time_s", "shot_time_s must be finite");

  ReadSensorsBlock(top, &m);
  ReadTruthBlock(top, &m);
  ReadEstimatorAndDetector(top, &m);
  ReadTags(top, &m);
  return m;
}

DatasetManifest Load(const std::string& text, const std::string& source,
                     const std::string& directory, const std::vector<std::string>& overrides) {
  Context ctx(source, /*columns=*/true);
  YAML::Node root = checked_yaml::ParseDocument(text, source);
  for (const std::string& o : overrides) checked_yaml::ApplyOverride(o, &root, &ctx);
  DatasetManifest m;
  m.path = source;
  m.directory = directory;
  try {
    return Read(ctx, root, m);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks types first
    throw InputError(source + ": " + e.what());
  }
}

}  // namespace

DatasetManifest LoadDatasetManifest(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  const std::string text = ReadInputFile(path, kMaxManifestBytes, "dataset manifest");
  const std::filesystem::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  return Load(text, path, dir, overrides);
}

DatasetManifest LoadDatasetManifestFromString(const std::string& yaml_text,
                                              const std::string& source_name,
                                              const std::string& directory,
                                              const std::vector<std::string>& overrides) {
  return Load(yaml_text, source_name, directory, overrides);
}

std::string ResolveDatasetPath(const DatasetManifest& manifest, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return file;
  return (std::filesystem::path(manifest.directory) / p).lexically_normal().string();
}

}  // namespace geoloc::scenes
