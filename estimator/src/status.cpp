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
  }
  return "unknown";
}

}  // namespace geoloc::estimator
