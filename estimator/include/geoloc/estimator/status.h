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
  // An iteration hit its cap with NO usable estimate: the paper's fixed
  // points, eqs (9) iterated and (16), or a least-squares solve that found
  // no usable solution (the result's estimate is not filled in).
  kNoConvergence,
  kNoIntersection,  // a terrain ray cast met no terrain within its range
  // A least-squares solve (joint_estimator.h, target_fusion.h) stopped at
  // its max_solver_iterations before a tolerance was met. Unlike every other
  // non-kOk status the estimate IS filled in (where the solver stopped, with
  // its covariance there), so a caller may use it knowingly; it is not kOk
  // because it is not the optimum. Distinct from kNoConvergence, which
  // carries no estimate and which callers treat as a failure.
  kIterationLimit,
};

// Stable snake_case name, used in reports and JSON ("too_few_bearings").
const char* StatusName(Status status);

// True for kOk and kIterationLimit: the result's estimate is filled in.
bool HasEstimate(Status status);

// How the last least-squares solve of a result ended: Ceres' TerminationType,
// kept in our own type so that the public headers need no Ceres.
enum class SolverTermination {
  kNotRun,         // the input failed before any solve
  kConvergence,    // a function, gradient or parameter tolerance was met
  kNoConvergence,  // max_solver_iterations reached (no time limit is set): kIterationLimit
  kFailure,        // Ceres could not go on (e.g. a cost that is not finite): kNoConvergence
  kUserSuccess,    // an iteration callback ended it (none is installed)
  kUserFailure,    // an iteration callback aborted it (none is installed)
};

// Stable snake_case name: "not_run", "convergence", "no_convergence",
// "failure", "user_success", "user_failure" (Ceres' names, lower case).
const char* SolverTerminationName(SolverTermination termination);

}  // namespace geoloc::estimator
