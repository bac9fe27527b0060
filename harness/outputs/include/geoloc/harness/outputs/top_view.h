#pragma once
// The top view of one flight, in the shape of the paper's Figs. 4 and 10:
// the true and the measured track (north up, east right, NED metres from
// geodetic_origin), the GOI and the target, the UAV at the single shot, each
// method's target estimate and, for methods with a covariance, its 1-sigma
// error ellipse. The figures are Vega-Lite specs (html_report.h) with the
// data computed here: the ellipse is points, from the eigen-decomposition of
// the north/east covariance block; Vega-Lite only draws the line.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct EllipseOutline {
  bool ok = false;
  std::string message;                  // why not, when !ok
  double semi_major_m = 0.0;            // sigma * sqrt(larger eigenvalue)
  double semi_minor_m = 0.0;            // sigma * sqrt(smaller eigenvalue)
  std::vector<Eigen::Vector2d> points;  // [north, east] metres; closed: first == last
};

// The `sigma` contour of N(centre, covariance) over (north, east): the points
// x with (x - c)^T P^-1 (x - c) = sigma^2, `points` of them (>= 4) around
// plus the first again. A covariance that is not finite, symmetric (to 1e-9
// relative) and positive definite has no ellipse: ok false with the reason,
// never a NaN.
EllipseOutline ErrorEllipseOutline(const Eigen::Vector2d& centre_ne_m,
                                   const Eigen::Matrix2d& covariance_ne_m2, double sigma = 1.0,
                                   int points = 72);

struct TopViewFigures {
  nlohmann::json flight;       // the whole flight: tracks, GOI, target, shot, estimates
  nlohmann::json target_zoom;  // around the target: truth, estimates, ellipses
  int estimates = 0;           // estimate points drawn (methods that succeeded)
  int ellipses = 0;            // ellipses drawn
  // Ellipses not drawn, by method: "joint_fused: covariance not positive definite ...".
  std::vector<std::string> notes;
};

// From one run's observations (the tracks: truth poses where known, the
// measured navigation) and its result. Truth that `observations.truth_known`
// lacks is left out.
TopViewFigures TopViewSpecs(const scenes::Scenario& scenario, const Observations& observations,
                            const RunResult& result);

class HtmlReport;

// Adds both figures to `page` (the ids "top-view" and "target-zoom" that
// docs/outputs.md lists): the flight under `flight_caption`, the target's
// surroundings with the count of estimates and ellipses and the notes.
void AddTopViewFigures(HtmlReport& page, const TopViewFigures& top,
                       const std::string& flight_caption);

}  // namespace geoloc::harness
