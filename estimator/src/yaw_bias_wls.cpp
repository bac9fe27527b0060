#include "geoloc/estimator/yaw_bias_wls.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace geoloc::estimator {

const char* WlsLinearizationName(WlsLinearization l) {
  return l == WlsLinearization::kPaperSingle ? "paper_single" : "iterated";
}

std::string YawBiasWlsOptions::Check() const {
  if (max_iterations < 1) return "YawBiasWlsOptions.max_iterations must be >= 1";
  if (!(step_tolerance_rad > 0.0)) return "YawBiasWlsOptions.step_tolerance_rad must be > 0";
  if (!(max_condition_number > 1.0)) return "YawBiasWlsOptions.max_condition_number must be > 1";
  if (!(covariance_floor_m2 > 0.0)) return "YawBiasWlsOptions.covariance_floor_m2 must be > 0";
  return equation.Check();
}

namespace {

struct WlsStep {
  Status status = Status::kOk;
  std::string message;
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero();  // [x_p, y_p, delta psi - linearisation point]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int used = 0;
  int rejected = 0;
};

// One solve of eq (9), linearised at psi_measured - yaw_lin_rad. The
// regressor is F(z_1, psi_measured - yaw_lin) = gamma_1 + B_k (delta psi -
// yaw_lin) + W, eq (8); for yaw_lin = 0 it is the paper's eq (8) verbatim.
WlsStep SolveOnce(const std::vector<Bearing>& bearings, const Eigen::Matrix3d& R_body_from_camera,
                  const MeasurementNoise& noise, double goi_down_m, double yaw_lin_rad,
                  const YawBiasWlsOptions& options) {
  WlsStep out;
  const Eigen::Matrix<double, 7, 7> Q1 = noise.Q1();
  const double Q2 = noise.Q2();
  const Eigen::Matrix2d Qg = noise.QGimbal();
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Bearing& b : bearings) {
    const GeolocationLinearization lin =
        LinearizeGeolocation(b, R_body_from_camera, goi_down_m, yaw_lin_rad, options.equation);
    if (lin.status != Status::kOk) {
      ++out.rejected;
      continue;
    }
    ++out.used;
    // Equation-error covariance A_k Q1 A_k^T + B_k Q2 B_k^T (after eq (8)),
    // and for a gimbal bearing G_k Q_g G_k^T: its mount is built from
    // reported pan and tilt whose noise W of eq (8) carries too. Each
    // bearing has its own mount, so G_k is per bearing.
    Eigen::Matrix2d cov = lin.A * Q1 * lin.A.transpose() + Q2 * lin.B * lin.B.transpose();
    if (TakesGimbalNoise(b, noise)) cov += lin.G * Qg * lin.G.transpose();
    cov += options.covariance_floor_m2 * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d W = cov.inverse();
    Eigen::Matrix<double, 2, 3> H;  // [I_2, B_k]
    H << Eigen::Matrix2d::Identity(), lin.B;
    normal += H.transpose() * W * H;
    rhs += H.transpose() * W * lin.F;
  }
  if (out.used < 2) {
    out.status = Status::kTooFewBearings;
    std::ostringstream m;
    m << "eq (9) needs at least 2 bearings below the horizon; got " << out.used << " of "
      << bearings.size() << " (" << out.rejected << " above the horizon)";
    out.message = m.str();
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(normal);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 0.0) || hi / lo > options.max_condition_number) {
    out.status = Status::kSingularNormalMatrix;
    std::ostringstream m;
    m << "eq (9) normal matrix is singular (eigenvalues " << lo << " .. " << hi
      << "): the bearings do not separate the GOI position from the yaw bias; fly a path "
         "along which the range to the GOI changes";
    out.message = m.str();
    return out;
  }
  out.covariance = normal.inverse();
  out.gamma = normal.ldlt().solve(rhs);
  return out;
}

}  // namespace

YawBiasWlsResult EstimateYawBiasWls(const std::vector<Bearing>& bearings,
                                    const Eigen::Matrix3d& R_body_from_camera,
                                    const MeasurementNoise& noise, double goi_down_m,
                                    const YawBiasWlsOptions& options, double initial_yaw_bias_rad) {
  YawBiasWlsResult result;
  result.linearization = options.linearization;
  std::string bad = options.Check();
  if (bad.empty()) bad = noise.Check();
  if (!bad.empty() || !std::isfinite(goi_down_m) || !std::isfinite(initial_yaw_bias_rad)) {
    result.status = Status::kInvalidInput;
    result.message = bad.empty() ? "goi_down_m and initial_yaw_bias_rad must be finite" : bad;
    return result;
  }
  if (bearings.size() < 2) {
    result.status = Status::kTooFewBearings;
    result.message = "eq (9) needs at least 2 bearings; got " + std::to_string(bearings.size());
    return result;
  }

  double yaw_lin =
      options.linearization == WlsLinearization::kPaperSingle ? 0.0 : initial_yaw_bias_rad;
  const int max_iterations =
      options.linearization == WlsLinearization::kPaperSingle ? 1 : options.max_iterations;
  for (int it = 1; it <= max_iterations; ++it) {
    const WlsStep step =
        SolveOnce(bearings, R_body_from_camera, noise, goi_down_m, yaw_lin, options);
    result.iterations = it;
    result.bearings_used = step.used;
    result.bearings_rejected = step.rejected;
    if (step.status != Status::kOk) {
      result.status = step.status;
      result.message = step.message;
      return result;
    }
    const double delta = step.gamma.z();
    yaw_lin += delta;
    result.goi_ne_m = step.gamma.head<2>();
    result.yaw_bias_rad = yaw_lin;
    result.covariance = step.covariance;
    if (options.linearization == WlsLinearization::kPaperSingle ||
        std::abs(delta) < options.step_tolerance_rad) {
      return result;
    }
  }
  result.status = Status::kNoConvergence;
  std::ostringstream m;
  m << "iterated eq (9) did not converge in " << options.max_iterations
    << " relinearisations (last delta psi " << result.yaw_bias_rad * 180.0 / M_PI << " deg)";
  result.message = m.str();
  return result;
}

}  // namespace geoloc::estimator
