#pragma once
// Every estimator result carries a Status and a message; no NaN ever stands
// in for a failure (docs/conventions.md, "Results").
#include <string>

namespace geoloc::estimator {

enum class Status {
  kOk = 0,
  kInvalidInput,          // options or measurements fail their Check()
  kTooFewBearings,        // fewer than two bearings (the paper needs N >= 2)
  kNoStereoPair,          // no pair reaches the baseline threshold, eqs (10), (12)
  kParallelRays,          // rays too close to parallel to triangulate, eq (13)
  kRayAboveHorizon,       // a bearing does not meet the ground plane, eq (1)
  kSingularNormalMatrix,  // the normal matrix of eq (9) cannot be inverted
  kNoConvergence,         // an iteration hit its cap, eqs (9) iterated, (16)
  kNoIntersection,        // a terrain ray cast met no terrain within its range
};

// Stable snake_case name, used in reports and JSON ("too_few_bearings").
const char* StatusName(Status status);

}  // namespace geoloc::estimator
