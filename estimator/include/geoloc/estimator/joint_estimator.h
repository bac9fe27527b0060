#pragma once
// Beyond the paper: the joint maximum-likelihood estimate of the GOI
// position g (3-D: north, east, down) and the yaw bias delta psi from all N
// bearings, initialised from the paper's method (calibration.h).
//
// Model (cramer_rao.h has it in full): frame k's true pose eta_k is reported
// with Gaussian noise (GPS, baro, AHRS; eqs (4)-(5), the yaw with the bias
// delta psi) and the GOI's normalised image coordinates z_k with pixel
// noise. Eliminating eta_k by linearisation about the measured pose gives a
// 2-D reprojection residual per bearing
//   r_k(g, dpsi) = z_k - pi(g; p~_k, psi~_k - dpsi, theta~_k, phi~_k)
// with covariance
//   S_k = Sigma_z + J_k Sigma_eta J_k^T,   J_k = d pi / d eta at the measured pose
// (the 5 deg yaw, pitch and roll noise dominate S_k; the pixel noise is a
// small part), and for a gimbal bearing with report noise
// + J_a Sigma_a J_a^T, J_a = d pi / d[pan, tilt] at the reported angles
// (docs/conventions.md, "Gimbal: pan and tilt"). The estimate minimises
// sum_k r_k^T S_k^-1 r_k, the negative log-likelihood of the linearised
// model, with Ceres Solver (automatic derivatives, dense normal Cholesky on
// the 4 unknowns); S_k is held fixed in a solve and re-evaluated at the new
// estimate between solves (`weight_updates`), the usual iteratively
// reweighted form of the Gaussian ML whose S depends on the unknowns. The
// GOI's altitude needs no stereo pair: the rays' convergence determines it,
// and the paper's h follows.
// A second-order bias correction follows the solve
// (`second_order_bias_correction`).
//
// Covariance: the [g, dpsi] block is ceres::Covariance at the optimum, i.e.
// (sum_k H_k^T S_k^-1 H_k)^-1 -- the Cramer-Rao bound of cramer_rao.h
// evaluated at the estimate instead of the truth. h is reported as
//   h = mean_k(down^_k) - g_down,   down^_k = (eta~_k + Sigma_eta J_k^T S_k^-1 r_k)_down,
// the ML estimate (in the linearised model) of the function "mean true UAV
// altitude over the bearings minus GOI altitude", and its variance and
// cross-covariances are the full-model functional covariance of
// cramer_rao.h with the solver's [g, dpsi] covariance.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

struct JointEstimatorOptions {
  // false: hold the GOI's down coordinate at the initial calibration's
  // (the "2-D + known h" variant); only north, east and dpsi are estimated.
  bool estimate_goi_down = true;
  int weight_updates = 2;              // solves, with S_k re-evaluated before each (>= 1)
  int max_solver_iterations = 50;      // Levenberg-Marquardt iterations per solve
  double function_tolerance = 1e-14;   // Ceres' relative cost change
  double gradient_tolerance = 1e-14;   // Ceres' max-norm of the projected gradient
  double parameter_tolerance = 1e-12;  // Ceres' relative step
  // > 0: a Cauchy loss on each whitened residual with this scale (in sigma
  // units), against wrong GOI detections; 0: plain least squares (the ML).
  double robust_loss_scale = 0.0;
  // A bearing whose GOI lies less than this in front of its camera at the
  // initial estimate is rejected (and counted), metres.
  double min_depth_m = 1.0;
  // Remove the estimator's O(sigma^2) bias after the solve: theta^ -= P E[score],
  // the score's mean at the truth (H_k, S_k and pi are evaluated at the noisy
  // measured pose) computed with sigma points eta^_k +- sigma_i e_i about the
  // ML-smoothed poses. Without it the 5 deg attitude noise biases the
  // loiter's GOI altitude by ~0.55 m (h rms 1.45x the CRLB, NEES too high).
  // It is a property of the noise model: on noise-free bearings with a
  // non-zero noise model it moves the estimate off the truth by about that
  // bias; turn it off (or use a zero noise model) there.
  bool second_order_bias_correction = true;
  // Added to S_k's diagonal, (normalised image units)^2, so that a noise-free
  // model (all sigma = 0) still has finite weights.
  double covariance_floor = 1e-14;
  std::string Check() const;  // empty when valid
};

struct JointEstimate {
  Status status = Status::kOk;
  std::string message;
  // delta psi hat, h hat, reference_down_m (the mean ML-smoothed UAV down over
  // the used bearings) and the GOI north/east: a drop-in for the paper's
  // calibration in LocateTargetSingleShot and FuseTarget.
  GoiCalibration calibration;
  Eigen::Vector3d goi_in_nav = Eigen::Vector3d::Zero();  // g hat, NED metres
  // Covariance over [g north, g east, g down, delta psi, h] (m^2, m rad, rad^2).
  // Rows/columns of a held parameter (estimate_goi_down = false) are zero
  // except h's share of the altitude noise.
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  double yaw_bias_sigma_rad() const;  // sqrt(covariance(3, 3))
  double h_sigma_m() const;           // sqrt(covariance(4, 4))
  GoiCalibration initial;             // where the solver started
  CalibrationResult paper;            // the paper's calibration (Calibrate* entry points only)
  double initial_cost = 0.0;          // 0.5 sum r^T S^-1 r at the start (first solve)
  double final_cost = 0.0;            // where the last solve stopped (the optimum when converged)
  // Levenberg-Marquardt iterations over all `weight_updates` solves (Ceres'
  // starting point not counted: a solve capped at max_solver_iterations = n
  // adds n).
  int solver_iterations = 0;
  // How the last solve ended. It decides the status: kNoConvergence (the
  // iteration cap) gives kIterationLimit, kFailure gives kNoConvergence. An
  // earlier solve only sets the next one's weights S_k, so its cap does not.
  SolverTermination solver_termination = SolverTermination::kNotRun;
  int bearings_used = 0;
  int bearings_rejected = 0;  // GOI behind the camera or too close at the initial estimate
};

// The joint estimate from `initial` (typically the paper's calibration).
// Failures: kInvalidInput (options, noise, non-finite initial),
// kTooFewBearings (fewer than 2 usable), kNoConvergence (Ceres reports no
// usable solution), kSingularNormalMatrix (the covariance is rank deficient:
// the bearings do not determine g and dpsi). kIterationLimit: the last solve
// stopped at max_solver_iterations; every estimate field is filled in, at
// the point where it stopped (status.h).
JointEstimate EstimateJoint(const std::vector<Bearing>& bearings,
                            const Eigen::Matrix3d& R_body_from_camera,
                            const MeasurementNoise& noise, const GoiCalibration& initial,
                            const JointEstimatorOptions& options = {});

// The paper's overflight calibration (Sec. III-A), then EstimateJoint from it.
// `paper` holds the initialisation; a failure there is the result's status.
JointEstimate CalibrateJointOverflight(const std::vector<Bearing>& bearings,
                                       const Eigen::Matrix3d& R_body_from_camera,
                                       const MeasurementNoise& noise,
                                       const OverflightCalibrationOptions& paper_options = {},
                                       const JointEstimatorOptions& options = {});

// The paper's loitering calibration (Sec. III-B), then EstimateJoint from it.
JointEstimate CalibrateJointLoiter(const std::vector<Bearing>& bearings,
                                   const Eigen::Matrix3d& R_body_from_camera,
                                   const MeasurementNoise& noise,
                                   const LoiterCalibrationOptions& paper_options = {},
                                   const JointEstimatorOptions& options = {});

}  // namespace geoloc::estimator
