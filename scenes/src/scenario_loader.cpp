#include "geoloc/scenes/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace geoloc::scenes {
namespace {

constexpr size_t kMaxTags = 1000;    // world.tags
constexpr size_t kMaxModels = 1000;  // world.models

std::string Num(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += item;
  }
  return joined;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Strict UTF-8 (RFC 3629): no overlong forms, surrogates or code points past
// U+10FFFF. Outputs are JSON, which needs it; checked on load, not when the
// first output is written after the whole flight.
bool IsUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= s.size()) return false;  // truncated sequence
    for (int k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    static const std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      const size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" when one of `candidates` is a few edits from `word`.
std::string Suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const size_t allowed = word.size() <= 4 ? 1 : (word.size() <= 8 ? 2 : 3);
  const std::string* best = nullptr;
  size_t best_distance = allowed + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  return best ? " (did you mean '" + *best + "'?)" : "";
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    default:
      return "an empty value";
  }
}

// Where errors point: the file and line, or the --set override that put the
// offending key or value into the tree.
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  void RecordOverride(const std::string& dotted_path, const std::string& text) {
    created_[dotted_path] = text;
  }

  std::string Where(const std::string& dotted_path, const YAML::Mark& mark) const {
    std::string prefix = dotted_path;
    while (!prefix.empty()) {
      const auto it = created_.find(prefix);
      if (it != created_.end()) return "--set " + it->second;
      const auto dot = prefix.rfind('.');
      if (dot == std::string::npos) break;
      prefix.resize(dot);
    }
    if (mark.line < 0) return source_;
    return source_ + ":" + std::to_string(mark.line + 1);
  }

  [[noreturn]] void Fail(const std::string& dotted_path, const YAML::Mark& mark,
                         const std::string& message) const {
    throw ScenarioError(Where(dotted_path, mark) + ": " + message);
  }

 private:
  std::string source_;
  std::map<std::string, std::string> created_;  // dotted path -> override text
};

template <typename E>
using EnumValues = std::vector<std::pair<std::string, E>>;

// One YAML map of the format, with the keys it may hold. Unknown and
// duplicate keys are rejected when it is made.
class Block {
 public:
  Block(const Context& ctx, const YAML::Node& node, std::string path, YAML::Mark mark,
        std::vector<std::string> known)
      : ctx_(ctx), path_(std::move(path)), mark_(mark), known_(std::move(known)) {
    if (!node.IsMap()) {
      ctx_.Fail(path_, mark_,
                (path_.empty() ? "the document" : path_) + ": expected a map of keys, got " +
                    Describe(node));
    }
    for (const auto& kv : node) {
      const YAML::Mark key_mark = kv.first.Mark();
      if (!kv.first.IsScalar()) {
        ctx_.Fail(path_, key_mark, "keys " + Where() + " must be plain names");
      }
      const std::string key = kv.first.Scalar();
      if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        ctx_.Fail(PathOf(key), key_mark,
                  "unknown key '" + key + "' " + Where() + " (known: " + Join(known_) + ")" +
                      Suggestion(key, known_));
      }
      const auto [it, inserted] = entries_.emplace(key, Entry{key_mark, kv.second});
      if (!inserted) {
        ctx_.Fail(PathOf(key), key_mark,
                  "duplicate key '" + key + "' " + Where() + " (first at line " +
                      std::to_string(it->second.mark.line + 1) + ")");
      }
    }
  }

  bool Has(const std::string& key) const { return entries_.count(key) > 0; }

  std::string PathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  void Require(const std::string& key, const std::string& why = "") const {
    if (!Has(key)) {
      ctx_.Fail(path_, mark_, "missing required key '" + key + "' " + Where() + why);
    }
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    const auto it = entries_.find(key);
    ctx_.Fail(PathOf(key), it == entries_.end() ? mark_ : it->second.mark, message);
  }

  void String(const std::string& key, std::string* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (!value->IsScalar()) Fail(key, PathOf(key) + ": expected a string, got " + Describe(*value));
    if (!IsUtf8(value->Scalar())) {
      Fail(key, PathOf(key) + ": is not valid UTF-8 text; save the file as UTF-8");
    }
    *out = value->Scalar();
  }

  void Double(const std::string& key, double* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (value->IsScalar()) {
      try {
        *out = value->as<double>();
        return;
      } catch (const YAML::Exception&) {
      }
    }
    Fail(key, PathOf(key) + ": expected a number, got " + Describe(*value));
  }

  void Int(const std::string& key, int* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (value->IsScalar()) {
      std::string text = value->Scalar();
      if (!text.empty() && text[0] == '+') text.erase(0, 1);
      int parsed = 0;
      const char* end = text.data() + text.size();
      const auto result = std::from_chars(text.data(), end, parsed, 10);
      if (!text.empty() && result.ec == std::errc() && result.ptr == end) {
        *out = parsed;
        return;
      }
    }
    Fail(key, PathOf(key) + ": expected an integer, got " + Describe(*value));
  }

  void Bool(const std::string& key, bool* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (value->IsScalar()) {
      const std::string& text = value->Scalar();
      if (text == "true" || text == "false") {
        *out = text == "true";
        return;
      }
    }
    Fail(key, PathOf(key) + ": expected true or false, got " + Describe(*value));
  }

  void UInt64(const std::string& key, std::uint64_t* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (value->IsScalar()) {
      const std::string& text = value->Scalar();
      std::uint64_t parsed = 0;
      const char* end = text.data() + text.size();
      const auto result = std::from_chars(text.data(), end, parsed, 10);
      if (!text.empty() && result.ec == std::errc() && result.ptr == end) {
        *out = parsed;
        return;
      }
    }
    Fail(key, PathOf(key) + ": expected a non-negative integer, got " + Describe(*value));
  }

  // A list of names, each one of `allowed` and none twice.
  void NameList(const std::string& key, const std::vector<std::string>& allowed,
                std::vector<std::string>* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    if (!value->IsSequence()) {
      Fail(key, PathOf(key) + ": expected a list such as [" + Join(allowed) + "], got " +
                    Describe(*value));
    }
    std::vector<std::string> names;
    for (size_t i = 0; i < value->size(); ++i) {
      const YAML::Node item = (*value)[i];
      const std::string item_path = PathOf(key) + "[" + std::to_string(i) + "]";
      if (!item.IsScalar() ||
          std::find(allowed.begin(), allowed.end(), item.Scalar()) == allowed.end()) {
        Fail(key, item_path + ": unknown value " + Describe(item) + " (allowed: " + Join(allowed) +
                      ")" + (item.IsScalar() ? Suggestion(item.Scalar(), allowed) : ""));
      }
      if (std::find(names.begin(), names.end(), item.Scalar()) != names.end()) {
        Fail(key, item_path + ": '" + item.Scalar() + "' is listed twice");
      }
      names.push_back(item.Scalar());
    }
    if (names.empty()) Fail(key, PathOf(key) + ": the list is empty; name at least one");
    *out = names;
  }

  // Fails when the list under `key` holds more than `max` items.
  void MaxItems(const std::string& key, size_t max) const {
    const YAML::Node* value = Find(key);
    if (value && value->IsSequence() && value->size() > max) {
      Fail(key, PathOf(key) + ": " + std::to_string(value->size()) + " items, over the limit of " +
                    std::to_string(max));
    }
  }

  // The maps of a list value, each checked against `known`; paths key[i].
  std::vector<Block> Items(const std::string& key, const std::vector<std::string>& known) const {
    std::vector<Block> items;
    const auto it = entries_.find(key);
    if (it == entries_.end()) return items;
    const YAML::Node& list = it->second.value;
    if (!list.IsSequence()) {
      Fail(key, PathOf(key) + ": expected a list of maps, got " + Describe(list));
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const YAML::Mark mark = item.Mark().line < 0 ? it->second.mark : item.Mark();
      items.emplace_back(ctx_, item, PathOf(key) + "[" + std::to_string(i) + "]", mark, known);
    }
    return items;
  }

  template <typename E>
  void Enum(const std::string& key, const EnumValues<E>& values, E* out) const {
    const YAML::Node* value = Find(key);
    if (!value) return;
    std::vector<std::string> names;
    for (const auto& [name, e] : values) {
      if (value->IsScalar() && value->Scalar() == name) {
        *out = e;
        return;
      }
      names.push_back(name);
    }
    const std::string hint = value->IsScalar() ? Suggestion(value->Scalar(), names) : "";
    Fail(key, PathOf(key) + ": unknown value " + Describe(*value) + " (allowed: " + Join(names) +
                  ")" + hint);
  }

  Block Child(const std::string& key, std::vector<std::string> known) const {
    const auto it = entries_.find(key);
    return Block(ctx_, it->second.value, PathOf(key), it->second.mark, std::move(known));
  }

 private:
  struct Entry {
    YAML::Mark mark;
    YAML::Node value;
  };

  std::string Where() const { return path_.empty() ? "at top level" : "in '" + path_ + "'"; }

  const YAML::Node* Find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.value;
  }

  const Context& ctx_;
  std::string path_;
  YAML::Mark mark_;  // where the map's key is (the document start for the top level)
  std::vector<std::string> known_;
  std::map<std::string, Entry> entries_;
};

void ReadCamera(const Block& cam, CameraSpec* camera) {
  cam.Require("mount");
  cam.Enum<CameraMountKind>(
      "mount", {{"forward", CameraMountKind::kForward}, {"side", CameraMountKind::kSide}},
      &camera->mount);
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

void ReadFlight(const Block& fl, FlightSpec* flight) {
  fl.Require("path");
  fl.Enum<PathKind>("path", {{"line", PathKind::kLine}, {"arc", PathKind::kArc}}, &flight->path);
  fl.Double("altitude_m", &flight->altitude_m);
  fl.Double("speed_mps", &flight->speed_mps);
  if (flight->path == PathKind::kLine) {
    if (fl.Has("arc")) {
      fl.Fail("arc",
              "flight.arc is only allowed when flight.path is arc (it is line); remove it or set "
              "flight.path: arc");
    }
    fl.Require("line", " (flight.path is line)");
    const Block line =
        fl.Child("line", {"start_north_m", "start_east_m", "heading_deg", "length_m"});
    line.Double("start_north_m", &flight->line.start_north_m);
    line.Double("start_east_m", &flight->line.start_east_m);
    line.Double("heading_deg", &flight->line.heading_deg);
    line.Double("length_m", &flight->line.length_m);
  } else {
    if (fl.Has("line")) {
      fl.Fail("line",
              "flight.line is only allowed when flight.path is line (it is arc); remove it or set "
              "flight.path: line");
    }
    fl.Require("arc", " (flight.path is arc)");
    const Block arc = fl.Child("arc", {"center_north_m", "center_east_m", "radius_m",
                                       "start_angle_deg", "sweep_deg", "direction"});
    arc.Double("center_north_m", &flight->arc.center_north_m);
    arc.Double("center_east_m", &flight->arc.center_east_m);
    arc.Double("radius_m", &flight->arc.radius_m);
    arc.Double("start_angle_deg", &flight->arc.start_angle_deg);
    arc.Double("sweep_deg", &flight->arc.sweep_deg);
    arc.Enum<ArcDirection>("direction",
                           {{"clockwise", ArcDirection::kClockwise},
                            {"counterclockwise", ArcDirection::kCounterClockwise}},
                           &flight->arc.direction);
  }
}

void ReadPoint(const Block& b, Eigen::Vector3d* p) {
  b.Double("north_m", &p->x());
  b.Double("east_m", &p->y());
  b.Double("down_m", &p->z());
}

void ReadWorld(const Block& w, WorldSpec* world) {
  if (w.Has("ground")) {
    const Block g =
        w.Child("ground", {"kind", "texture", "texture_size_m", "down_m", "gltf", "albedo"});
    GroundSpec& out = world->ground;
    g.Enum<GroundKind>("kind", {{"plane", GroundKind::kPlane}, {"gltf", GroundKind::kGltf}},
                       &out.kind);
    g.String("texture", &out.texture);
    g.Double("texture_size_m", &out.texture_size_m);
    g.Double("down_m", &out.down_m);
    g.String("gltf", &out.gltf);
    g.Double("albedo", &out.albedo);
    if (out.kind == GroundKind::kGltf) {
      for (const char* key : {"texture", "texture_size_m", "down_m", "albedo"}) {
        if (g.Has(key)) {
          g.Fail(key, std::string("world.ground.") + key +
                          " is only used with kind: plane (a glTF terrain carries its own "
                          "material); remove it");
        }
      }
      g.Require("gltf", " (world.ground.kind is gltf)");
    }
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
    t.Enum<TagRole>(
        "role",
        {{"goi", TagRole::kGoi}, {"target", TagRole::kTarget}, {"clutter", TagRole::kClutter}},
        &tag.role);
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
}

Scenario Read(const Context& ctx, const YAML::Node& root) {
  if (!root.IsMap()) {
    ctx.Fail("", root.Mark(),
             "expected a map of scenario keys at top level, got " + Describe(root));
  }
  const Block top(ctx, root, "", root.Mark(),
                  {"name", "maneuver", "geodetic_origin", "camera", "flight", "sensors", "goi",
                   "target", "estimator", "world", "render", "renderer", "detector"});
  Scenario s;
  top.String("name", &s.name);
  top.Require("maneuver");
  top.Enum<Maneuver>("maneuver",
                     {{"overflight", Maneuver::kOverflight}, {"loiter", Maneuver::kLoiter}},
                     &s.maneuver);

  if (top.Has("geodetic_origin")) {
    const Block g = top.Child("geodetic_origin", {"latitude_deg", "longitude_deg", "height_m"});
    g.Double("latitude_deg", &s.geodetic_origin.latitude_deg);
    g.Double("longitude_deg", &s.geodetic_origin.longitude_deg);
    g.Double("height_m", &s.geodetic_origin.height_m);
  }

  top.Require("camera");
  ReadCamera(top.Child("camera",
                       {"mount", "depression_deg", "frame_rate_hz", "width_px", "height_px",
                        "fov_deg", "fov_axis", "fx_px", "fy_px", "cx_px", "cy_px", "distortion"}),
             &s.camera);

  top.Require("flight");
  ReadFlight(top.Child("flight", {"path", "altitude_m", "speed_mps", "line", "arc"}), &s.flight);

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
  const Block target = top.Child("target", {"north_m", "east_m", "down_m", "shot_time_s"});
  ReadPoint(target, &s.target.p_in_nav);
  target.Require("shot_time_s");
  target.Double("shot_time_s", &s.target.shot_time_s);

  if (top.Has("estimator")) {
    const Block b = top.Child(
        "estimator", {"linearization", "max_wls_iterations", "wls_step_tolerance_deg", "l1", "l2",
                      "rectification", "fixed_point_tolerance_deg", "fixed_point_max_iterations",
                      "initial_yaw_bias_deg", "terrain_height_error_m", "methods"});
    EstimatorSpec& e = s.estimator;
    b.Enum<WlsLinearization>("linearization",
                             {{"paper_single", WlsLinearization::kPaperSingle},
                              {"iterated", WlsLinearization::kIterated}},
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
  }

  if (top.Has("world")) {
    s.has_world = true;
    ReadWorld(top.Child("world", {"ground", "tags", "models"}), &s.world);
  }
  top.Enum<RendererBackend>(
      "renderer", {{"embree", RendererBackend::kEmbree}, {"osmesa", RendererBackend::kOsmesa}},
      &s.renderer);
  if (top.Has("detector")) {
    const Block d = top.Child("detector", {"quad_decimate", "quad_sigma", "refine_edges",
                                           "decode_sharpening", "max_hamming", "threads"});
    d.Double("quad_decimate", &s.detector.quad_decimate);
    d.Double("quad_sigma", &s.detector.quad_sigma);
    d.Bool("refine_edges", &s.detector.refine_edges);
    d.Double("decode_sharpening", &s.detector.decode_sharpening);
    d.Int("max_hamming", &s.detector.max_hamming);
    d.Int("threads", &s.detector.threads);
  }
  if (top.Has("render")) {
    s.has_render = true;
    ReadRender(top.Child("render",
                         {"spp", "seed", "exposure", "gamma", "sun_azimuth_deg",
                          "sun_elevation_deg", "sun_irradiance", "sky_ambient", "shadows", "noise",
                          "exposure_time_s", "motion_blur", "output", "depth_exr", "id_mask"}),
               &s.render);
  }
  return s;
}

// Puts "a.b.c=value" into the tree, making the maps on the way.
void ApplyOverride(const std::string& text, YAML::Node* root, Context* ctx) {
  const std::string where = "--set " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(where + ": malformed override; expected path.to.key=value");
  }
  const std::string path = Trim(text.substr(0, eq));
  if (path.empty()) {
    throw ScenarioError(where + ": malformed override; the key path before '=' is empty");
  }
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(Trim(path.substr(start, dot == std::string::npos ? dot : dot - start)));
    if (parts.back().empty()) {
      throw ScenarioError(where + ": malformed override; empty key in the path '" + path + "'");
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + ": cannot read the value as YAML: " + e.msg);
  }

  if (!root->IsMap()) {
    if (root->IsDefined() && !root->IsNull()) {
      throw ScenarioError(where + ": the document is not a map of keys");
    }
    root->reset(YAML::Node(YAML::NodeType::Map));
  }
  // reset() rebinds a handle; operator= on a Node would overwrite the node
  // it refers to (yaml-cpp reference semantics).
  YAML::Node node;
  node.reset(*root);
  std::string dotted;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    dotted += (i == 0 ? "" : ".") + parts[i];
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      if (!child.IsDefined()) ctx->RecordOverride(dotted, text);
      child = YAML::Node(YAML::NodeType::Map);
    } else if (!child.IsMap()) {
      throw ScenarioError(where + ": '" + dotted + "' holds " + Describe(child) +
                          ", not a map of keys");
    }
    node.reset(child);
  }
  YAML::Node leaf = node[parts.back()];
  leaf = value;
  ctx->RecordOverride(path, text);
}

Scenario Load(const std::string& yaml_text, const std::string& source_name,
              const std::vector<std::string>& overrides) {
  Context ctx(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line < 0 ? 0 : e.mark.line;
    throw ScenarioError(source_name + ":" + std::to_string(line + 1) + ": YAML syntax error: " +
                        e.msg + " (column " + std::to_string(e.mark.column + 1) + ")");
  }
  for (const std::string& text : overrides) {
    ApplyOverride(text, &root, &ctx);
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

}  // namespace geoloc::scenes
