// ReadDataset's navigation log (docs/dataset-format.md, "navigation"): its
// columns, units and records, each checked with the line and column it
// came from.
#include <cmath>
#include <cstdio>

#include "dataset_reader_internal.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness::dataset_internal {

using scenes::InputError;
using scenes::Wgs84;

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

int OneOf(const csv::Table& t, const std::vector<std::string>& names, const std::string& hint) {
  int found = -1;
  for (const std::string& n : names) {
    const int i = t.Find(n);
    if (i < 0) continue;
    if (found >= 0) {
      throw InputError(t.Where(t.header_line, t.header_columns[i]) + ": columns '" +
                       t.header[found] + "' and '" + n + "' give the same quantity; keep one");
    }
    found = i;
  }
  if (found >= 0) return found;
  std::string alternatives;
  for (size_t i = 1; i < names.size(); ++i) alternatives += (i == 1 ? " (or " : ", ") + names[i];
  if (!alternatives.empty()) alternatives += ")";
  // A bare quantity name is the usual mistake: say which unit to add.
  const std::string bare = names[0].substr(0, names[0].rfind('_'));
  const std::string unitless = t.Find(bare) >= 0
                                   ? "; the column '" + bare + "' has no unit: rename it " +
                                         names[0] + (names.size() > 1 ? " or " + names[1] : "")
                                   : "";
  throw InputError(t.Where(t.header_line, 1) + ": missing column '" + names[0] + "'" +
                   alternatives + ", " + hint + "; the header has: " + t.HeaderList() + unitless);
}

namespace {

// The columns of a navigation log, by index into its header (-1: absent).
struct NavigationColumns {
  int time = -1;
  // latitude_deg, longitude_deg, height_m, or north_m, east_m, down_m/up_m.
  int p0 = -1, p1 = -1, p2 = -1;
  int pan = -1, tilt = -1;  // a gimbal's reported angles
  int yaw = -1, pitch = -1, roll = -1;
  bool has_lat = false;  // the position is WGS84 (else NED from geodetic_origin)
  bool degrees = false;  // the attitude's unit (else radians)
};

// The log's columns, checked: one set of position columns, a gimbal's
// angles exactly when `gimbal`, one unit for the attitude. Sets
// log.position and log.attitude_in_degrees.
NavigationColumns NavigationColumnsOf(const csv::Table& t, bool gimbal, NavigationLog& log) {
  NavigationColumns c;
  c.time = OneOf(t, {"time_s"}, "the record's time in seconds");
  c.has_lat =
      t.Find("latitude_deg") >= 0 || t.Find("longitude_deg") >= 0 || t.Find("height_m") >= 0;
  const bool has_ne = t.Find("north_m") >= 0 || t.Find("east_m") >= 0 || t.Find("down_m") >= 0 ||
                      t.Find("up_m") >= 0;
  if (c.has_lat && has_ne) {
    throw InputError(t.Where(t.header_line, 1) +
                     ": the log gives its position both as latitude/longitude/height and as "
                     "north/east; keep one set of position columns");
  }
  if (!c.has_lat && !has_ne) {
    throw InputError(t.Where(t.header_line, 1) +
                     ": missing position columns: give latitude_deg, longitude_deg, height_m "
                     "(WGS84, ellipsoidal height) or north_m, east_m and down_m or up_m (metres "
                     "from geodetic_origin); the header has: " +
                     t.HeaderList());
  }
  if (c.has_lat) {
    log.position = NavPositionColumns::kWgs84;
    c.p0 = OneOf(t, {"latitude_deg"}, "WGS84 latitude in degrees");
    c.p1 = OneOf(t, {"longitude_deg"}, "WGS84 longitude in degrees");
    c.p2 = OneOf(t, {"height_m"}, "WGS84 ellipsoidal height in metres");
  } else {
    c.p0 = OneOf(t, {"north_m"}, "metres north of geodetic_origin");
    c.p1 = OneOf(t, {"east_m"}, "metres east of geodetic_origin");
    c.p2 = OneOf(t, {"down_m", "up_m"}, "metres below (down_m) or above (up_m) geodetic_origin");
    log.position = t.header[c.p2] == "down_m" ? NavPositionColumns::kNorthEastDown
                                              : NavPositionColumns::kNorthEastUp;
  }
  // A gimbal's per-record angles change the camera's mount frame by frame
  // (the estimators take a mount per bearing); with a fixed mount such a log
  // is refused rather than read with its gimbal columns dropped.
  if (gimbal) {
    c.pan = OneOf(t, {"gimbal_pan_deg"}, "the gimbal's reported pan (camera.mount: gimbal)");
    c.tilt = OneOf(t, {"gimbal_tilt_deg"}, "the gimbal's reported tilt (camera.mount: gimbal)");
  }
  for (size_t i = 0; i < t.header.size(); ++i) {
    const int column = static_cast<int>(i);
    if (t.header[i].rfind("gimbal", 0) == 0 && column != c.pan && column != c.tilt) {
      throw InputError(t.Where(t.header_line, t.header_columns[i]) + ": column '" + t.header[i] +
                       (gimbal ? "': unknown gimbal column; a gimbal's log gives gimbal_pan_deg "
                                 "and gimbal_tilt_deg"
                               : "': per-record gimbal angles are not supported with a fixed "
                                 "mount; declare camera.mount: gimbal in the manifest (and drop "
                                 "camera.depression_deg), or, if the gimbal held still, give its "
                                 "angles as camera.mount and camera.depression_deg and drop the "
                                 "column"));
    }
  }
  c.yaw = OneOf(t, {"yaw_deg", "yaw_rad"}, "the AHRS yaw (heading, clockwise from north)");
  c.pitch = OneOf(t, {"pitch_deg", "pitch_rad"}, "the AHRS pitch (nose up positive)");
  c.roll = OneOf(t, {"roll_deg", "roll_rad"}, "the AHRS roll (right wing down positive)");
  c.degrees = t.header[c.yaw] == "yaw_deg";
  if ((t.header[c.pitch] == "pitch_deg") != c.degrees ||
      (t.header[c.roll] == "roll_deg") != c.degrees) {
    throw InputError(t.Where(t.header_line, t.header_columns[c.pitch]) +
                     ": yaw, pitch and roll must share one unit (all _deg or all _rad)");
  }
  log.attitude_in_degrees = c.degrees;
  return c;
}

// Every record of the log into log.records (NED positions) or `wgs84`
// (latitude/longitude, converted later against the origin), with its line
// in log.lines and, for a gimbal, its angles in log.gimbal; each value
// range-checked, the times strictly increasing.
void ReadNavigationRecords(const csv::Table& t, const NavigationColumns& columns, bool gimbal,
                           NavigationLog& log, std::vector<Wgs84>* wgs84) {
  const int time = columns.time, p0 = columns.p0, p1 = columns.p1, p2 = columns.p2;
  const int pan = columns.pan, tilt = columns.tilt;
  const int yaw = columns.yaw, pitch = columns.pitch, roll = columns.roll;
  const bool has_lat = columns.has_lat, degrees = columns.degrees;
  const double max_pitch = degrees ? 90.0 : M_PI / 2;
  log.records.reserve(t.rows.size());
  log.lines.reserve(t.rows.size());
  double previous = 0.0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const csv::Row& row = t.rows[r];
    const double time_s = csv::Number(t, row, time);
    if (r > 0 && !(time_s > previous)) {
      throw InputError(t.Where(row, time) + ": time_s " + Num(time_s) +
                       (time_s == previous ? " repeats" : " is before") +
                       " the previous record's " + Num(previous) + " (line " +
                       std::to_string(t.rows[r - 1].line) +
                       "): time runs backwards; the log must be sorted by time, one record per "
                       "time");
    }
    previous = time_s;
    const double a = csv::Number(t, row, p0);
    const double b = csv::Number(t, row, p1);
    const double c = csv::Number(t, row, p2);
    auto check = [&](int index, double value, double lo, double hi, const char* what) {
      if (value >= lo && value <= hi) return;
      throw InputError(t.Where(row, index) + ": " + t.header[index] + " " + Num(value) +
                       " is outside [" + Num(lo) + ", " + Num(hi) + "]: " + what);
    };
    estimator::NavMeasurement nav;
    nav.time_s = time_s;
    if (has_lat) {
      check(p0, a, -90, 90, "a latitude in degrees");
      check(p1, b, -180, 180, "a longitude in degrees");
      check(p2, c, -1e5, 1e5, "an ellipsoidal height in metres");
      wgs84->push_back(Wgs84{a, b, c});
    } else {
      check(p0, a, -1e7, 1e7, "metres from the origin");
      check(p1, b, -1e7, 1e7, "metres from the origin");
      check(p2, c, -1e7, 1e7, "metres from the origin");
      nav.p_in_nav = {a, b, log.position == NavPositionColumns::kNorthEastDown ? c : -c};
    }
    const double y = csv::Number(t, row, yaw);
    const double p = csv::Number(t, row, pitch);
    const double l = csv::Number(t, row, roll);
    const double max_yaw = degrees ? 3600.0 : 20 * M_PI;  // ten turns: a heading, wrapped or not
    check(yaw, y, -max_yaw, max_yaw, "a yaw angle");
    check(pitch, p, -max_pitch, max_pitch, "a pitch angle");
    check(roll, l, -2 * max_pitch, 2 * max_pitch, "a roll angle");
    auto rad = [degrees](double v) { return degrees ? geometry::DegToRad(v) : v; };
    nav.attitude.yaw_rad = rad(y);
    nav.attitude.pitch_rad = rad(p);
    nav.attitude.roll_rad = rad(l);
    if (gimbal) {
      const double pan_deg = csv::Number(t, row, pan);
      const double tilt_deg = csv::Number(t, row, tilt);
      check(pan, pan_deg, -360.0, 360.0, "a gimbal pan in degrees");
      check(tilt, tilt_deg, -90.0, 180.0, "a gimbal tilt in degrees");
      log.gimbal.push_back({geometry::DegToRad(pan_deg), geometry::DegToRad(tilt_deg)});
    }
    log.records.push_back(nav);
    log.lines.push_back(row.line);
  }
}

}  // namespace

NavigationLog ReadNavigation(const std::string& path, bool gimbal, bool* geodetic,
                             std::vector<Wgs84>* wgs84) {
  const std::string text = scenes::ReadInputFile(path, kMaxNavigationCsvBytes, "navigation log");
  const csv::Table t = csv::Parse(text, path, kMaxNavigationRecords, "navigation log");
  NavigationLog log;
  log.path = path;
  const NavigationColumns columns = NavigationColumnsOf(t, gimbal, log);
  if (t.rows.empty()) {
    throw InputError(t.Where(t.header_line + 1, 1) +
                     ": the navigation log has a header but no records");
  }
  *geodetic = columns.has_lat;
  ReadNavigationRecords(t, columns, gimbal, log, wgs84);
  return log;
}

}  // namespace geoloc::harness::dataset_internal
