#pragma once
// Beyond the paper's single shot (eqs (17)-(18)): the target from every
// frame that sees it, given the calibration (delta psi hat and the GOI's
// altitude), with a robust loss so that a wrong or shifted detection does
// not drag the fix.
//
// Residual of target bearing k (the model of joint_estimator.h):
//   r_k(t) = z_k - pi(t; p~_k, psi~_k - dpsi^, theta~_k, phi~_k),
//   S_k = Sigma_z + J_k Sigma_eta J_k^T  (at the current estimate;
//         + J_a Sigma_a J_a^T for a gimbal bearing with report noise),
// minimised as sum_k rho(|W_k r_k|^2) (W_k^T W_k = S_k^-1, rho Huber or
// Cauchy with its scale in sigma units of the whitened residual) by Ceres.
// The target's down is the GOI's (Sec. IV: "the GOI's altitude can be
// approximated as the target's altitude"; kGoiPlane) or free (kFree, when
// the views triangulate it).
//
// Covariance: P_t = (sum_k w_k H_k^T S_k^-1 H_k)^-1 (w_k the robust weight
// rho' at the optimum, H_k = d pi / d t) given the calibration, plus the
// calibration's own uncertainty carried through the implicit function
// t^(dpsi^, g_down^):  G = -P_t sum_k w_k H_k^T S_k^-1 d pi_k / d(dpsi, g_down),
//   Cov t = P_t + G Sigma_cal G^T   (kGoiPlane: t_down = g_down, so its row is Sigma_cal's).
// The calibration errors and the target frames' noise are taken as
// independent (they share frames where both are seen; the correlation is
// left out).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

enum class TargetAltitudeMode {
  kGoiPlane,  // down = the calibration's GOI down (Sec. IV); north, east estimated
  kFree,      // north, east, down estimated (needs views from distinct places)
};
const char* TargetAltitudeModeName(TargetAltitudeMode mode);

enum class RobustLoss {
  kNone,    // least squares (the ML under Gaussian noise)
  kHuber,   // quadratic within `robust_loss_scale` sigma, linear beyond
  kCauchy,  // log(1 + s / scale^2): redescending, a far outlier has ~no weight
};
const char* RobustLossName(RobustLoss loss);

struct TargetFusionOptions {
  TargetAltitudeMode altitude = TargetAltitudeMode::kGoiPlane;
  RobustLoss loss = RobustLoss::kCauchy;
  double robust_loss_scale = 2.0;  // sigma units of the whitened residual
  int weight_updates = 2;          // solves, S_k re-evaluated before each (>= 1)
  int max_solver_iterations = 50;  // per solve
  double min_depth_m = 1.0;        // bearings whose initial target lies closer are rejected, metres
  double covariance_floor = 1e-14;  // added to S_k's diagonal, (normalised image units)^2
  // Residual weights below this mark a bearing as an outlier (counted only).
  double outlier_weight = 0.5;
  std::string Check() const;  // empty when valid
};

struct FusedTarget {
  Status status = Status::kOk;
  std::string message;
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // target, NED metres
  // NED covariance with the calibration's uncertainty (m^2).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // NED covariance given the calibration (its errors left out), m^2.
  Eigen::Matrix3d covariance_given_calibration = Eigen::Matrix3d::Zero();
  Eigen::Vector3d initial_in_nav =
      Eigen::Vector3d::Zero();  // per-coordinate median of single shots
  std::vector<double> weights;  // robust weight rho' in (0, 1] per USED bearing, in input order
  std::vector<int> used_index;  // input index of each used bearing
  int bearings_used = 0;
  int bearings_rejected = 0;  // target behind the camera / ray above the horizon at the start
  int outliers = 0;           // used bearings with weight < outlier_weight
  double final_cost = 0.0;    // where the last solve stopped (the optimum when converged)
  // Levenberg-Marquardt iterations over all `weight_updates` solves (Ceres'
  // starting point not counted: a solve capped at max_solver_iterations = n
  // adds n).
  int solver_iterations = 0;
  // How the last solve ended; its cap (kNoConvergence) gives kIterationLimit,
  // as in joint_estimator.h.
  SolverTermination solver_termination = SolverTermination::kNotRun;
};

// `calibration` supplies delta psi hat and the GOI down; `calibration_covariance`
// is the covariance of [delta psi (rad), GOI down (m)] (e.g. rows/cols 3 and 2
// of JointEstimate::covariance; zero to leave it out). Needs 1 usable bearing
// in kGoiPlane, 2 in kFree. Failures: kInvalidInput, kTooFewBearings,
// kNoConvergence, kSingularNormalMatrix (kFree with views that do not
// triangulate). kIterationLimit: the last solve stopped at
// max_solver_iterations; the fix and its covariance are filled in where it
// stopped (status.h).
FusedTarget FuseTarget(const std::vector<Bearing>& target_bearings,
                       const Eigen::Matrix3d& R_body_from_camera, const MeasurementNoise& noise,
                       const GoiCalibration& calibration,
                       const Eigen::Matrix2d& calibration_covariance,
                       const TargetFusionOptions& options = {});

}  // namespace geoloc::estimator
