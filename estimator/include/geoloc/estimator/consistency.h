#pragma once
// Consistency of a reported covariance: the normalised estimation error
// squared (NEES, Bar-Shalom, Li & Kirubarajan, "Estimation with Applications
// to Tracking and Navigation", 2001, Sec. 5.4.2) and its chi-square band.
//
// For an estimator whose error e ~ N(0, P) with P the covariance it reports,
// NEES = e^T P^-1 e is chi-square with d = dim(e) degrees of freedom, so the
// sum of M independent runs' NEES is chi-square with M d dof and the
// Monte Carlo mean NEES lies, with probability `confidence` (two-sided),
// in
//   [chi2_{(1-c)/2}(M d) / M,  chi2_{(1+c)/2}(M d) / M]
// e.g. [chi2_0.025(M d) / M, chi2_0.975(M d) / M] for c = 0.95. A mean above
// the band: the reported covariance is too small (overconfident); below: too
// large (pessimistic).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace geoloc::estimator {

// e^T P^-1 e. Returns +infinity (never NaN) when the sizes differ, an entry is
// not finite, or P is not symmetric positive definite.
double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance);

// Standard normal quantile Phi^-1(p) for p in (0, 1): Acklam's rational
// approximation refined by one Halley step on erfc (|error| < 1e-14).
// Returns -inf / +inf for p <= 0 / p >= 1.
double NormalQuantile(double p);

// Chi-square quantile with `dof` degrees of freedom by the Wilson-Hilferty
// cube-root normal approximation (Wilson & Hilferty 1931):
//   chi2_p(k) ~= k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3,  z_p = Phi^-1(p).
// Relative error below 1% for k >= 3 and 0.1% for k >= 30 in the tails used
// here (p in [0.005, 0.995]); clamped at 0. dof must be > 0.
double ChiSquareQuantile(double p, double dof);

struct NeesBand {
  double lower = 0.0;  // chi2_{(1-c)/2}(M d) / M
  double upper = 0.0;  // chi2_{(1+c)/2}(M d) / M
};
// The two-sided band for the mean NEES of `runs` runs with `dof` each.
NeesBand NeesConsistencyBand(int dof, int runs, double confidence = 0.95);

struct NeesSummary {
  int runs = 0;             // finite NEES values averaged
  int non_finite = 0;       // runs whose NEES was +inf (bad covariance), left out of the mean
  int dof = 0;              // d
  double mean = 0.0;        // mean NEES over the finite runs
  NeesBand band;            // for `runs` runs
  bool consistent = false;  // band.lower <= mean <= band.upper (and runs > 0)
};
NeesSummary SummarizeNees(const std::vector<double>& nees, int dof, double confidence = 0.95);

}  // namespace geoloc::estimator
