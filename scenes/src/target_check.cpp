// The targets' part of Scenario::Check (docs/scenario-format.md, "target"
// and "targets"): names, tracks, shot times, and which world tag marks which
// target.
#include "target_check.h"

#include <cmath>
#include <set>
#include <string>

#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

std::string Num(double value) { return MessageNumber(value, 10); }

std::string Point(const Eigen::Vector3d& p) {
  return "(" + Num(p.x()) + ", " + Num(p.y()) + ", " + Num(p.z()) + ")";
}

bool NameCharactersOk(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string CheckTrack(const std::string& at, const TargetTrack& track, double duration_s) {
  const std::string key = at + ".track";
  if (track.points_in_nav.size() < 2 || track.points_in_nav.size() > kMaxTrackPoints) {
    return key + ".points must hold 2 to " + std::to_string(kMaxTrackPoints) + " points (got " +
           std::to_string(track.points_in_nav.size()) + ")";
  }
  if (!(std::isfinite(track.speed_mps) && track.speed_mps > 0.0 &&
        track.speed_mps <= kMaxSpeedMps)) {
    return key + ".speed_mps must be in (0, " + Num(kMaxSpeedMps) + "] m/s (got " +
           Num(track.speed_mps) + ")";
  }
  if (!(track.start_time_s >= 0.0 && track.start_time_s <= duration_s)) {
    return key + ".start_time_s must be within the flight, [0, " + Num(duration_s) + "] s (got " +
           Num(track.start_time_s) + ")";
  }
  for (size_t i = 0; i < track.points_in_nav.size(); ++i) {
    const Eigen::Vector3d& p = track.points_in_nav[i];
    const std::string point = key + ".points[" + std::to_string(i) + "]";
    if (!p.allFinite()) return point + " must be finite (got " + Point(p) + ")";
    if (p.cwiseAbs().maxCoeff() > kMaxPathLengthM) {
      return point + " is more than " + Num(kMaxPathLengthM) + " m from the origin (got " +
             Point(p) + ")";
    }
    if (i > 0 && (p - track.points_in_nav[i - 1]).norm() < 1e-3) {
      return point + " repeats the point before it " + Point(p) +
             "; a track's points must be at least 1 mm apart (to wait, set start_time_s)";
    }
  }
  return "";
}

}  // namespace

std::string CheckTargets(const Scenario& s, double duration_s) {
  if (s.other_targets.size() > kMaxTargets) {
    return "targets holds " + std::to_string(s.other_targets.size()) +
           " items, over the limit of " + std::to_string(kMaxTargets);
  }
  const std::vector<const TargetSpec*> all = s.AllTargets();
  std::set<std::string> names;
  std::set<int> tag_ids;
  for (size_t i = 0; i < all.size(); ++i) {
    const TargetSpec& t = *all[i];
    const std::string at = s.TargetKey(i);
    if (!NameCharactersOk(t.name)) {
      return at + ".name must be 1 to 64 of A-Z a-z 0-9 _ - (got \"" + t.name +
             "\"); it names the target's columns and blocks in the outputs";
    }
    if (t.name == "goi" || (i > 0 && t.name == "target")) {
      return at + ".name \"" + t.name +
             "\" is reserved (detections.csv's object column names the GOI " +
             "\"goi\" and the primary \"target\"); choose another";
    }
    if (!names.insert(t.name).second) {
      return at + ".name \"" + t.name + "\" is used by an earlier target" +
             (t.name == "target" ? " (the primary target's default name)" : "") +
             "; give every target its own name";
    }
    if ((i == 0) != (t.role == TargetRole::kPrimary)) {
      return at + ".role must be " + (i == 0 ? "primary" : "secondary or decoy") + " (got " +
             TargetRoleName(t.role) + ")";
    }
    if (t.tag_id < -1) {
      return at + ".tag_id must be >= 0, the id of the world tag that marks it (got " +
             std::to_string(t.tag_id) + ")";
    }
    if (t.tag_id >= 0 && !tag_ids.insert(t.tag_id).second) {
      return at + ".tag_id " + std::to_string(t.tag_id) +
             " is an earlier target's; each target has its own tag";
    }
    if (!t.p_in_nav.allFinite()) {
      return at + ".north_m, east_m, down_m must be finite (got " + Point(t.p_in_nav) + ")";
    }
    if (t.track) {
      const std::string bad = CheckTrack(at, *t.track, duration_s);
      if (!bad.empty()) return bad;
    }
    if (t.role != TargetRole::kDecoy && !(t.shot_time_s >= 0.0 && t.shot_time_s <= duration_s)) {
      return at + ".shot_time_s must be within the flight, [0, " + Num(duration_s) + "] s (got " +
             Num(t.shot_time_s) + ")";
    }
  }
  return "";
}

int Scenario::TagOfTarget(size_t index_in_all) const {
  const std::vector<const TargetSpec*> all = AllTargets();
  if (index_in_all >= all.size()) return -1;
  const TargetSpec& t = *all[index_in_all];
  for (size_t k = 0; k < world.tags.size(); ++k) {
    const TagSpec& tag = world.tags[k];
    if (tag.role != TagRole::kTarget) continue;
    // Without tag ids (one target), the one role: target tag is the primary's.
    if (t.tag_id < 0 ? (other_targets.empty() && index_in_all == 0) : tag.id == t.tag_id) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

std::string CheckTargetTags(const Scenario& s) {
  if (!s.has_world) return "";  // the synthetic mode draws no tags
  const std::vector<const TargetSpec*> all = s.AllTargets();
  const bool several = all.size() > 1;
  const bool lone = !several && all[0]->tag_id < 0;
  if (several) {
    for (size_t i = 0; i < all.size(); ++i) {
      if (all[i]->tag_id < 0) {
        return s.TargetKey(i) +
               ".tag_id is missing: with several targets each names the id of the world tag "
               "(role: target) that marks it";
      }
    }
  }
  for (size_t i = 0; i < all.size(); ++i) {
    const TargetSpec& t = *all[i];
    const int k = s.TagOfTarget(i);
    if (k < 0) {
      if (t.tag_id >= 0) {
        return s.TargetKey(i) + ".tag_id " + std::to_string(t.tag_id) +
               " names no world.tags item with role: target; add that tag or fix the id";
      }
      continue;  // the rendered source says it needs one
    }
    const TagSpec& tag = s.world.tags[k];
    const std::string at = "world.tags[" + std::to_string(k) + "]";
    for (size_t j = 0; j < s.world.tags.size(); ++j) {
      if (j != size_t(k) && s.world.tags[j].role == TagRole::kTarget &&
          s.world.tags[j].id == tag.id && t.tag_id >= 0) {
        return "world.tags[" + std::to_string(j) + "] and " + at +
               " both have role target and id " + std::to_string(tag.id) +
               "; a target's tag must be the only one with its id";
      }
    }
    if (!lone && (tag.p_in_nav - t.p_in_nav).norm() > 1e-3) {  // lone: below, for every tag
      return at + " marks " + s.TargetKey(i) + " (\"" + t.name + "\") but its centre " +
             Point(tag.p_in_nav) + " is not the target's " + (t.moves() ? "track start " : "") +
             Point(t.p_in_nav) + "; give both the same north_m, east_m, down_m";
    }
    if (t.track) {
      if (s.world.ground.kind != GroundKind::kPlane) {
        return s.TargetKey(i) +
               ".track: a moving target's tag is drawn over world.ground.kind: plane only (tags "
               "lie flat and a terrain's pads stay put); use a plane ground or a static target";
      }
      for (size_t p = 0; p < t.track->points_in_nav.size(); ++p) {
        const double dz = t.track->points_in_nav[p].z() - tag.p_in_nav.z();
        if (std::abs(dz) > 1e-3) {
          return s.TargetKey(i) + ".track.points[" + std::to_string(p) + "].down_m is " +
                 Num(t.track->points_in_nav[p].z()) + " but its tag lies at down_m " +
                 Num(tag.p_in_nav.z()) +
                 ": a tagged target's track is level (tags lie flat); give every point the "
                 "tag's down_m";
        }
      }
    }
  }
  // Every role: target tag marks one target. A lone target without a
  // tag_id is marked by the role: target tags, each at the target (checked
  // below for the first, which the rendered mode detects; here the rest).
  for (size_t k = 0; k < s.world.tags.size(); ++k) {
    const TagSpec& tag = s.world.tags[k];
    if (tag.role != TagRole::kTarget) continue;
    const std::string at = "world.tags[" + std::to_string(k) + "]";
    if (lone) {
      if ((tag.p_in_nav - all[0]->p_in_nav).norm() > 1e-3) {
        return at + " has role target but its centre " + Point(tag.p_in_nav) + " is not target " +
               Point(all[0]->p_in_nav) + "; give both the same north_m, east_m, down_m";
      }
      continue;
    }
    bool linked = false;
    for (size_t i = 0; i < all.size(); ++i) linked = linked || s.TagOfTarget(i) == int(k);
    if (!linked) {
      return at + " has role target (id " + std::to_string(tag.id) +
             ") but no target names it: give its target tag_id: " + std::to_string(tag.id) +
             ", or make it role: clutter";
    }
  }
  return "";
}

}  // namespace geoloc::scenes
