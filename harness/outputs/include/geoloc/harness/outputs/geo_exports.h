#pragma once
// The outputs of `geoloc run` that map and C2 tools read, beside
// estimate.json: estimate.geojson (RFC 7946), estimate.kml (KML 2.2) and
// target.cot.xml (one Cursor-on-Target event). docs/outputs.md documents
// every member. All heights are WGS84 ellipsoidal; times are a fixed
// simulated epoch plus flight time, so the same scenario and seed give the
// same bytes.
#include <Eigen/Core>
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// The flight starts at this instant in every time the exports write: the
// capture time of a simulated flight is not real, and a wall-clock time
// would make the outputs differ run to run.
inline constexpr const char* kSimulatedEpoch = "2000-01-01T00:00:00Z";

// CoT's "unknown" for ce and le, metres.
inline constexpr double kCotUnknownError = 9999999.0;

// The 1-sigma ellipse of the north/east block of a NED covariance.
struct HorizontalEllipse {
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double orientation_deg = 0.0;  // the major axis, clockwise from north, in [0, 180)
};
HorizontalEllipse EllipseFromCovariance(const Eigen::Matrix3d& covariance_ned_m2);

// Circular error, 90%: the radius R with P(|e_horizontal| <= R) = 0.9 for
// e ~ N(0, the north/east block), computed exactly (numerically), not with
// the near-circular approximation 2.1460 sqrt((sa^2 + sb^2) / 2).
double Ce90FromCovariance(const Eigen::Matrix3d& covariance_ned_m2);
// Linear error, 90%: 1.6449 sigma_down (the two-sided 90% quantile of a
// 1-D Gaussian).
double Le90FromCovariance(const Eigen::Matrix3d& covariance_ned_m2);

// The estimate the CoT event reports: the first successful of joint_fused,
// joint, paper; nullptr when none succeeded.
const MethodResult* BestTargetEstimate(const RunResult& result);

// "2000-01-01T00:00:12.345Z": the simulated epoch plus `seconds`, to the ms.
std::string SimulatedTimeIso8601(double seconds);

struct GeoExports {
  std::string geojson;  // estimate.geojson
  std::string kml;      // estimate.kml
  std::string cot;      // target.cot.xml
};

// The three files of a run that located the target (a failed run writes
// none of them, as it writes no estimate.json).
GeoExports FormatGeoExports(const scenes::Scenario& scenario, const Observations& observations,
                            const RunResult& result, const RunProvenance& provenance);

// Writes the non-empty files into the existing directory `dir` (the run's
// staging directory). Throws OutputError naming the file on I/O errors.
void WriteGeoExports(const std::string& dir, const GeoExports& exports);

}  // namespace geoloc::harness
