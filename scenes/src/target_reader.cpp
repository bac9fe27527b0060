// The reader of the scenario's targets (docs/scenario-format.md, "target"
// and "targets"): the primary `target:` block and the `targets:` list, each
// static at north_m/east_m/down_m or moving along a `track:`, whose points
// may be latitude/longitude (GeographicLib, as flight waypoints). Value
// ranges and the tags that mark them are Scenario::Check's.
#include <string>
#include <vector>

#include "scenario_blocks.h"

namespace geoloc::scenes {
namespace {

using checked_yaml::Block;

const std::vector<std::string>& TrackKeys() {
  static const std::vector<std::string> keys = {"points", "speed_mps", "start_time_s"};
  return keys;
}

void ReadTrack(const Block& t, const GeodeticOrigin* origin, TargetTrack* out) {
  t.Require("points");
  t.Require("speed_mps");
  t.MaxItems("points", kMaxTrackPoints);
  t.Double("speed_mps", &out->speed_mps);
  t.Double("start_time_s", &out->start_time_s);
  const std::vector<Block> items =
      t.Items("points", {"north_m", "east_m", "down_m", "latitude_deg", "longitude_deg"});
  if (items.size() < 2) {
    t.Fail("points", t.PathOf("points") + " has " + std::to_string(items.size()) +
                         " point(s); a track needs at least 2 (a target that stays put gives "
                         "north_m, east_m, down_m and no track)");
  }
  out->points_in_nav.clear();
  for (const Block& p : items) {
    if (!p.Has("north_m") && !p.Has("east_m") && !p.Has("latitude_deg") &&
        !p.Has("longitude_deg")) {
      p.Fail("north_m", p.PathOf("north_m") +
                            ": a track point needs a position: north_m and east_m (NED "
                            "metres) or latitude_deg and longitude_deg");
    }
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    ReadNedPoint(p, &point);
    ReadGeodetic(p, "latitude_deg", "longitude_deg", "north_m", "east_m", origin, &point.x(),
                 &point.y());
    out->points_in_nav.push_back(point);
  }
}

}  // namespace

const std::vector<std::string>& TargetKeys() {
  static const std::vector<std::string> keys = {"name",   "role",   "tag_id", "north_m",
                                                "east_m", "down_m", "track",  "shot_time_s"};
  return keys;
}

void ReadTargetBlock(const Block& b, const GeodeticOrigin* origin, TargetRole role,
                     TargetSpec* out) {
  out->role = role;
  b.String("name", &out->name);
  b.Int("tag_id", &out->tag_id);
  if (b.Has("track")) {
    for (const char* key : {"north_m", "east_m", "down_m"}) {
      if (b.Has(key)) {
        b.Fail(key, b.PathOf(key) +
                        ": a moving target starts at its track's first point; give either "
                        "north_m/east_m/down_m (static) or track (moving), not both");
      }
    }
    TargetTrack track;
    ReadTrack(b.Child("track", TrackKeys()), origin, &track);
    out->p_in_nav = track.points_in_nav.front();
    out->track = track;
  } else {
    ReadNedPoint(b, &out->p_in_nav);
  }
  if (role == TargetRole::kDecoy) {
    if (b.Has("shot_time_s")) {
      b.Fail("shot_time_s", b.PathOf("shot_time_s") +
                                ": a decoy is never geolocated, so it has no shot; remove it "
                                "or make the target role: secondary");
    }
  } else {
    b.Require("shot_time_s");
    b.Double("shot_time_s", &out->shot_time_s);
  }
}

void ReadTargetList(const Block& top, const GeodeticOrigin* origin, std::vector<TargetSpec>* out) {
  top.MaxItems("targets", kMaxTargets);
  out->clear();
  for (const Block& item : top.Items("targets", TargetKeys())) {
    item.Require("name");
    TargetRole role = TargetRole::kSecondary;
    if (item.Has("role")) {
      std::string name;
      item.String("role", &name);
      if (name == "primary") {
        item.Fail("role", item.PathOf("role") +
                              ": the primary target is the `target:` block; a targets: item is "
                              "secondary (geolocated and scored) or decoy (never geolocated)");
      }
      item.Enum<TargetRole>(
          "role", {{"secondary", TargetRole::kSecondary}, {"decoy", TargetRole::kDecoy}}, &role);
    }
    TargetSpec target;
    ReadTargetBlock(item, origin, role, &target);
    out->push_back(target);
  }
}

}  // namespace geoloc::scenes
