#pragma once
// How `geoloc run` and `geoloc estimate` end (harness/pipeline/flight.h),
// as the exit codes of exit_codes.h.
#include "exit_codes.h"
#include "geoloc/harness/pipeline/flight.h"

namespace geoloc::app {

inline int FlightExitCode(const harness::FlightResult& result) {
  switch (result.status) {
    case harness::FlightStatus::kOk:
      return kExitOk;
    case harness::FlightStatus::kEstimationFailed:
      return kExitEstimation;
    case harness::FlightStatus::kExpectationFailed:
      return kExitExpectation;
  }
  return kExitInternal;
}

}  // namespace geoloc::app
