#include "geoloc/estimator/consistency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace geoloc::estimator {

double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Index d = error.size();
  if (d == 0 || covariance.rows() != d || covariance.cols() != d) return kInf;
  if (!error.allFinite() || !covariance.allFinite()) return kInf;
  if (!covariance.isApprox(covariance.transpose(), 1e-9)) return kInf;
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success) return kInf;
  const Eigen::VectorXd w = llt.matrixL().solve(error);
  const double n = w.squaredNorm();
  return std::isfinite(n) ? n : kInf;
}

double NormalQuantile(double p) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // P. J. Acklam's coefficients (relative error 1.15e-9).
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p, Phi(x) = erfc(-x / sqrt 2) / 2.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double ChiSquareQuantile(double p, double dof) {
  if (!(dof > 0.0)) return 0.0;
  const double z = NormalQuantile(p);
  if (!std::isfinite(z)) return z > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  const double v = 2.0 / (9.0 * dof);
  const double t = 1.0 - v + z * std::sqrt(v);
  return t > 0.0 ? dof * t * t * t : 0.0;
}

NeesBand NeesConsistencyBand(int dof, int runs, double confidence) {
  NeesBand band;
  if (dof <= 0 || runs <= 0 || !(confidence > 0.0 && confidence < 1.0)) return band;
  const double k = static_cast<double>(dof) * runs;
  band.lower = ChiSquareQuantile(0.5 * (1.0 - confidence), k) / runs;
  band.upper = ChiSquareQuantile(0.5 * (1.0 + confidence), k) / runs;
  return band;
}

NeesSummary SummarizeNees(const std::vector<double>& nees, int dof, double confidence) {
  NeesSummary s;
  s.dof = dof;
  double sum = 0.0;
  for (double n : nees) {
    if (std::isfinite(n)) {
      sum += n;
      ++s.runs;
    } else {
      ++s.non_finite;
    }
  }
  if (s.runs == 0) return s;
  s.mean = sum / s.runs;
  s.band = NeesConsistencyBand(dof, s.runs, confidence);
  s.consistent = s.band.lower <= s.mean && s.mean <= s.band.upper;
  return s;
}

}  // namespace geoloc::estimator
