// The camera mount keys of docs/scenario-format.md: camera.mount's fixed
// and gimbal kinds (azimuth_deg, roll_deg) and the camera.gimbal block.
// Value ranges are Scenario::Check's (GimbalSpec::Check); here, which keys
// go with which mount and gimbal mode.
#include <string>
#include <vector>

#include "checked_yaml.h"
#include "scenario_blocks.h"

namespace geoloc::scenes {
namespace {

using checked_yaml::Block;
using checked_yaml::EnumValues;

const char* ModeName(GimbalMode mode) {
  switch (mode) {
    case GimbalMode::kPointAt:
      return "point_at";
    case GimbalMode::kHoldDepression:
      return "hold_depression";
    case GimbalMode::kSchedule:
      return "schedule";
  }
  return "";
}

// `key`, when present, must belong to mode `owner`.
void OnlyWith(const Block& g, GimbalMode mode, GimbalMode owner, const std::string& key) {
  if (mode != owner && g.Has(key)) {
    g.Fail(key, g.PathOf(key) + " is only used with mode: " + ModeName(owner) + " (mode is " +
                    ModeName(mode) + "); remove it or change the mode");
  }
}

void ReadGimbal(const Block& g, GimbalSpec* out) {
  g.Require("mode", " (point_at, hold_depression or schedule)");
  g.Enum<GimbalMode>("mode",
                     {{"point_at", GimbalMode::kPointAt},
                      {"hold_depression", GimbalMode::kHoldDepression},
                      {"schedule", GimbalMode::kSchedule}},
                     &out->mode);
  for (const char* key : {"aim", "point"}) OnlyWith(g, out->mode, GimbalMode::kPointAt, key);
  for (const char* key : {"azimuth_deg", "depression_deg"}) {
    OnlyWith(g, out->mode, GimbalMode::kHoldDepression, key);
  }
  OnlyWith(g, out->mode, GimbalMode::kSchedule, "schedule");

  g.Enum<GimbalAim>(
      "aim",
      {{"goi", GimbalAim::kGoi}, {"target", GimbalAim::kTarget}, {"point", GimbalAim::kPoint}},
      &out->aim);
  if (out->aim == GimbalAim::kPoint) {
    g.Require("point", " (aim: point needs point: {north_m, east_m, down_m})");
    ReadNedPoint(g.Child("point", {"north_m", "east_m", "down_m"}), &out->point_in_nav);
  } else if (g.Has("point")) {
    g.Fail("point",
           g.PathOf("point") + " is only used with aim: point; remove it or set aim: point");
  }
  g.Double("azimuth_deg", &out->azimuth_deg);
  g.Double("depression_deg", &out->depression_deg);
  if (out->mode == GimbalMode::kSchedule) {
    g.Require("schedule", " (a list of {time_s, pan_deg, tilt_deg})");
    g.MaxItems("schedule", kMaxGimbalSchedule);
    out->schedule.clear();
    for (const Block& e : g.Items("schedule", {"time_s", "pan_deg", "tilt_deg"})) {
      GimbalScheduleEntry entry;
      e.Require("time_s");
      e.Double("time_s", &entry.time_s);
      e.Require("pan_deg");
      e.Double("pan_deg", &entry.pan_deg);
      e.Require("tilt_deg");
      e.Double("tilt_deg", &entry.tilt_deg);
      out->schedule.push_back(entry);
    }
  }
  g.Double("pan_min_deg", &out->pan_min_deg);
  g.Double("pan_max_deg", &out->pan_max_deg);
  g.Double("tilt_min_deg", &out->tilt_min_deg);
  g.Double("tilt_max_deg", &out->tilt_max_deg);
  g.Double("max_rate_deg_s", &out->max_rate_deg_s);
  if (g.Has("report")) {
    const Block r = g.Child("report", GimbalReportKeys());
    r.Double("bias_pan_deg", &out->report.bias_pan_deg);
    r.Double("bias_tilt_deg", &out->report.bias_tilt_deg);
    r.Double("sigma_pan_deg", &out->report.sigma_pan_deg);
    r.Double("sigma_tilt_deg", &out->report.sigma_tilt_deg);
  }
}

}  // namespace

const std::vector<std::string>& CameraMountKeys() {
  static const std::vector<std::string> keys = {"azimuth_deg", "roll_deg", "gimbal"};
  return keys;
}
const std::vector<std::string>& GimbalKeys() {
  static const std::vector<std::string> keys = {
      "mode",        "aim",         "point",        "azimuth_deg",  "depression_deg", "schedule",
      "pan_min_deg", "pan_max_deg", "tilt_min_deg", "tilt_max_deg", "max_rate_deg_s", "report"};
  return keys;
}
const std::vector<std::string>& GimbalReportKeys() {
  static const std::vector<std::string> keys = {"bias_pan_deg", "bias_tilt_deg", "sigma_pan_deg",
                                                "sigma_tilt_deg"};
  return keys;
}

void ReadCameraMount(const Block& cam, CameraSpec* camera) {
  cam.Enum("mount", CameraMountNames(), &camera->mount);
  const bool fixed = camera->mount == CameraMountKind::kFixed;
  const bool gimbal = camera->mount == CameraMountKind::kGimbal;
  for (const char* key : {"azimuth_deg", "roll_deg"}) {
    if (!fixed && cam.Has(key)) {
      cam.Fail(key, cam.PathOf(key) +
                        " is only used with mount: fixed (forward and side are the fixed mount "
                        "at azimuth 0 and 90 deg, roll 0); set mount: fixed or remove it");
    }
  }
  if (gimbal && cam.Has("depression_deg")) {
    cam.Fail("depression_deg", cam.PathOf("depression_deg") +
                                   " is for fixed mounts; a gimbal holds a depression with "
                                   "camera.gimbal.mode: hold_depression and its depression_deg");
  }
  if (gimbal) {
    cam.Require("gimbal", " (mount: gimbal needs a camera.gimbal block with its mode)");
    ReadGimbal(cam.Child("gimbal", GimbalKeys()), &camera->gimbal);
  } else if (cam.Has("gimbal")) {
    cam.Fail("gimbal", cam.PathOf("gimbal") +
                           " is only used with mount: gimbal; remove it or set "
                           "mount: gimbal");
  }
  cam.Double("azimuth_deg", &camera->azimuth_deg);
  cam.Double("roll_deg", &camera->roll_deg);
}

}  // namespace geoloc::scenes
