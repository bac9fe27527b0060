#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kTooFewBearings:
      return "too_few_bearings";
    case Status::kNoStereoPair:
      return "no_stereo_pair";
    case Status::kParallelRays:
      return "parallel_rays";
    case Status::kRayAboveHorizon:
      return "ray_above_horizon";
    case Status::kSingularNormalMatrix:
      return "singular_normal_matrix";
    case Status::kNoConvergence:
      return "no_convergence";
    case Status::kNoIntersection:
      return "no_intersection";
    case Status::kIterationLimit:
      return "iteration_limit";
  }
  return "unknown";
}

bool HasEstimate(Status status) {
  return status == Status::kOk || status == Status::kIterationLimit;
}

const char* SolverTerminationName(SolverTermination termination) {
  switch (termination) {
    case SolverTermination::kNotRun:
      return "not_run";
    case SolverTermination::kConvergence:
      return "convergence";
    case SolverTermination::kNoConvergence:
      return "no_convergence";
    case SolverTermination::kFailure:
      return "failure";
    case SolverTermination::kUserSuccess:
      return "user_success";
    case SolverTermination::kUserFailure:
      return "user_failure";
  }
  return "unknown";
}

}  // namespace geoloc::estimator
