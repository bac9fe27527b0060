#pragma once
// Does the camera's clock run off the navigation log's? A constant offset
// between them pairs every GOI bearing with the wrong navigation state, so
// the bearings disagree with the track. FitTimeOffset searches the offset
// (1-D: a grid, then a golden-section refinement) at which they agree best
// with the log re-interpolated to it:
//  * with the GOI's truth (a surveyed GOI), the known GOI's mean
//    reprojection residual, minimised over the yaw bias: the systematic
//    part of the disagreement, which the noise does not move (the mean of
//    white noise is zero whatever its level);
//  * without, a GOI fitted to all bearings (north, east and the yaw bias by
//    Gauss-Newton, its down from the calibration), each bearing's squared
//    residual weighted by 1 / ((1 - w)^2 + w^2), w its interpolation weight:
//    white noise on the records has that share of its variance between
//    them, which would otherwise draw the search to half-record offsets.
//
// A straight flight or a circle flown at constant speed and attitude cannot
// show an offset without a surveyed GOI: shifting time there is a rigid
// motion of the whole track (a translation, a rotation about the centre)
// that moves the GOI's estimate and nothing else. Nor, with a side camera
// circling a GOI at the centre, even with one. The fit reports what it found
// and warns only when the offset it finds is significant and at least half a
// frame interval from the given one.
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct TimeOffsetSearchOptions {
  double half_range_s = 1.0;  // offsets searched: the given one +- this, s
  double step_s = 0.0;        // grid step, s; 0 = a fifth of the frame interval, at most 0.05 s
  int max_bearings = 100;     // GOI bearings used, evenly spaced (the calibration is O(N^2))
  // Warn when the residual at the given offset exceeds the best by more than
  // this many times its standard error (a chi-square statistic: 13.8 is the
  // 99.9% point of 2 degrees of freedom, 99.98% of 1).
  double significance = 13.8;
  std::string Check() const;  // empty when valid
};

struct TimeOffsetFit {
  bool searched = false;  // false: too few GOI bearings, or no calibration at the given offset
  std::string message;    // why it was not searched, or what it found (the warning's text)
  double given_offset_s = 0.0;
  double best_offset_s = 0.0;
  double searched_from_s = 0.0, searched_to_s = 0.0;  // the range, s
  // The residual at the given and the best offset, normalised image units^2:
  // against the truth |mean reprojection residual|^2, without the weighted
  // mean squared residual about the fitted GOI.
  double residual_at_given = 0.0;
  double residual_at_best = 0.0;
  int bearings = 0;              // GOI bearings the search used
  bool against_truth = false;    // reference: the GOI's truth (else the fixes' mean)
  bool suggests_offset = false;  // a significant drop at an offset half a frame or more away
};

// `observations`: collected at `given_offset_s` (navigation time = frame
// time + offset) from frames matched to `navigation`; `scenario`: the
// dataset's view (ScenarioView), whose GOI truth is used when
// observations.truth_known.points. Throws scenes::InputError for bad options.
TimeOffsetFit FitTimeOffset(const scenes::Scenario& scenario, const Observations& observations,
                            const NavTimeline& navigation, double given_offset_s,
                            const TimeOffsetSearchOptions& options = {});

}  // namespace geoloc::harness
