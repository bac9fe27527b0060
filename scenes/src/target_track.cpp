// A target's position and velocity over time (scenario.h, TargetSpec and
// TargetTrack): static, or along a polyline at constant speed. Every source
// (synthetic projection, the renderer's moving tags, the scoring) asks here,
// so a frame's truth is one function of its time.
#include <cmath>
#include <optional>
#include <string>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {
namespace {

// Arc length of the polyline, metres.
double TrackLengthM(const TargetTrack& track) {
  double length_m = 0.0;
  for (size_t i = 1; i < track.points_in_nav.size(); ++i) {
    length_m += (track.points_in_nav[i] - track.points_in_nav[i - 1]).norm();
  }
  return length_m;
}

// Where along the track a time falls: segment points[index - 1] ->
// points[index], `fraction` of its `length_m`. None before the start,
// after the last point, or for a track that cannot move.
struct TrackSegment {
  size_t index = 0;
  double fraction = 0.0;
  double length_m = 0.0;
};

std::optional<TrackSegment> SegmentAt(const TargetTrack& track, double t_s) {
  if (!(track.speed_mps > 0.0) || !(t_s >= track.start_time_s)) return std::nullopt;
  const std::vector<Eigen::Vector3d>& p = track.points_in_nav;
  double remaining_m = (t_s - track.start_time_s) * track.speed_mps;
  for (size_t i = 1; i < p.size(); ++i) {
    const double segment_m = (p[i] - p[i - 1]).norm();
    if (remaining_m < segment_m) return TrackSegment{i, remaining_m / segment_m, segment_m};
    remaining_m -= segment_m;
  }
  return std::nullopt;
}

}  // namespace

const char* TargetRoleName(TargetRole role) {
  switch (role) {
    case TargetRole::kPrimary:
      return "primary";
    case TargetRole::kSecondary:
      return "secondary";
    case TargetRole::kDecoy:
      return "decoy";
  }
  return "";
}

double TargetSpec::TravelTimeS() const {
  if (!track || !(track->speed_mps > 0.0)) return 0.0;
  return TrackLengthM(*track) / track->speed_mps;
}

Eigen::Vector3d TargetSpec::PositionAt(double t_s) const {
  if (!track || track->points_in_nav.empty()) return p_in_nav;
  if (!(track->speed_mps > 0.0) || !(t_s > track->start_time_s))
    return track->points_in_nav.front();
  const std::optional<TrackSegment> s = SegmentAt(*track, t_s);
  if (!s) return track->points_in_nav.back();  // arrived
  const std::vector<Eigen::Vector3d>& p = track->points_in_nav;
  return p[s->index - 1] + (p[s->index] - p[s->index - 1]) * s->fraction;
}

Eigen::Vector3d TargetSpec::VelocityAt(double t_s) const {
  if (!track) return Eigen::Vector3d::Zero();
  const std::optional<TrackSegment> s = SegmentAt(*track, t_s);
  if (!s) return Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3d>& p = track->points_in_nav;
  return (p[s->index] - p[s->index - 1]) * (track->speed_mps / s->length_m);
}

std::vector<const TargetSpec*> Scenario::AllTargets() const {
  std::vector<const TargetSpec*> all = {&target};
  for (const TargetSpec& t : other_targets) all.push_back(&t);
  return all;
}

std::string Scenario::TargetKey(size_t index_in_all) const {
  return index_in_all == 0 ? "target" : "targets[" + std::to_string(index_in_all - 1) + "]";
}

}  // namespace geoloc::scenes
