#pragma once
// The Cramer-Rao lower bound (CRLB) for the yaw bias delta psi, the relative
// altitude h, the GOI and any target, under the measurement model of the
// paper's eqs (4)-(5) and the camera:
//
//   per frame k, true pose eta_k = [north, east, down, yaw, pitch, roll]
//   (nuisance parameters), reported as
//     eta~_k = eta_k + delta psi e_yaw + n_eta,  n_eta ~ N(0, diag(sigma_n^2, sigma_e^2,
//              sigma_d^2, sigma_yaw^2, sigma_pitch^2, sigma_roll^2))   (Q_1, Q_2 of (4)-(5))
//   and each point X_j it sees, as normalised image coordinates
//     z_kj = pi(X_j, eta_k) + n_z,  n_z ~ N(0, diag(sigma_image_x^2, sigma_image_y^2)),
//   pi the pinhole projection through R_body_from_camera (eq (1) read backwards).
//   A frame with its own (gimbal) mount, built from reported pan and tilt
//   with white noise (MeasurementNoise::sigma_pan_rad, sigma_tilt_rad), has
//   that noise too: z_kj = pi(X_j, eta_k, a_k) + n_z, a~_k = a_k + n_a,
//   eliminated with eta_k (a frame's points share it; ray_model.h).
//
// The parameters are theta = [X_0 (GOI, 3-D), X_1.. (targets, 3-D or 2-D
// with the GOI's down coordinate, Sec. IV's assumption), delta psi] and the
// nuisance eta_1..eta_N. The Fisher information of this Gaussian model at
// the truth, with the nuisance eliminated by its Schur complement,
//   J = sum_k A_k - B_k D_k^-1 B_k^T      (blocks in estimator/src/ray_model.h)
// equals sum_k H_k^T S_k^-1 H_k of the marginal model (H_k = d pi / d theta,
// S_k = Sigma_z + J_eta Sigma_eta J_eta^T): the bound the joint estimator
// (joint_estimator.h) is built to reach. CRLB = J^-1.
//
// h is a function of theta and the nuisance: h = mean_k(down_k) - X_0,down
// over the frames that see the GOI (the paper's sign, eq (2), and the
// reference altitude of docs/conventions.md). Its bound is that of a linear
// functional f = c^T theta + sum_k e_k^T eta_k of the full model,
//   var f >= (c - sum B_k D_k^-1 e_k)^T J^-1 (c - sum B_k D_k^-1 e_k) + sum e_k^T D_k^-1 e_k,
// which contains the baro's sigma_d^2 / N of the reference and its
// correlation with the GOI's down.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

struct CrlbPoint {
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // truth, NED metres
  // true: the point's down coordinate is the GOI's (point 0's), so only its
  // north and east are unknowns (the paper's single shot, Sec. IV).
  // Ignored for point 0.
  bool down_tied_to_goi = false;
};

struct CrlbFrame {
  NavMeasurement true_nav;       // the TRUE pose (yaw without the bias)
  std::vector<int> points_seen;  // indices into the points; each an image measurement
  // The TRUE mount of this frame (a gimbal); unset = the fixed mount
  // argument. A frame that has one takes the gimbal report noise of the
  // noise model.
  std::optional<Eigen::Matrix3d> R_body_from_camera;
};

struct CramerRaoOptions {
  double min_depth_m = 1e-3;  // a point closer than this along the optical axis is an error, metres
  std::string Check() const;  // empty when valid
};

struct CramerRaoBound {
  Status status = Status::kOk;
  std::string message;
  // theta's layout: for each point its free coordinates (north, east, down;
  // or north, east when tied), then delta psi (radians).
  Eigen::MatrixXd information;    // J
  Eigen::MatrixXd covariance;     // J^-1, the CRLB of theta
  std::vector<int> point_offset;  // index of point j's north in theta
  int yaw_bias_index = 0;         // index of delta psi in theta
  // Bound on the NED covariance of each point (a tied point's down row is
  // the GOI's), metres^2.
  std::vector<Eigen::Matrix3d> point_covariance_ned;
  // [GOI north, east, down, delta psi, h] (m, rad, m): the layout of
  // JointEstimate::covariance.
  Eigen::Matrix<double, 5, 5> goi_yaw_h_covariance = Eigen::Matrix<double, 5, 5>::Zero();
  double yaw_bias_sigma_rad = 0.0;  // sqrt of the delta psi bound
  double h_sigma_m = 0.0;           // sqrt of the h bound
  int frames_used = 0;
  int observations_used = 0;
};

// The bound for `points` (point 0 is the GOI) seen from `frames`. Needs
// every sigma of `noise` > 0 (a zero sigma makes the information infinite)
// but the gimbal's, which may be 0 (the reported angles exact).
// Fails with kInvalidInput (bad input, a point behind a camera) or
// kSingularNormalMatrix (J not invertible: the geometry does not determine
// theta, e.g. a single view of a 3-D point).
CramerRaoBound ComputeCramerRaoBound(const std::vector<CrlbFrame>& frames,
                                     const std::vector<CrlbPoint>& points,
                                     const Eigen::Matrix3d& R_body_from_camera,
                                     const MeasurementNoise& noise,
                                     const CramerRaoOptions& options = {});

// The GOI alone, seen from every pose in `true_poses` (the calibration's
// bound: delta psi, h and the GOI).
// The GOI-only bound over the frames given (their points_seen ignored: each
// sees the GOI), for per-frame mounts (a gimbal).
CramerRaoBound ComputeGoiCramerRaoBound(const std::vector<CrlbFrame>& goi_frames,
                                        const Eigen::Vector3d& goi_in_nav,
                                        const Eigen::Matrix3d& R_body_from_camera,
                                        const MeasurementNoise& noise,
                                        const CramerRaoOptions& options = {});
CramerRaoBound ComputeGoiCramerRaoBound(const std::vector<NavMeasurement>& true_poses,
                                        const Eigen::Vector3d& goi_in_nav,
                                        const Eigen::Matrix3d& R_body_from_camera,
                                        const MeasurementNoise& noise,
                                        const CramerRaoOptions& options = {});

}  // namespace geoloc::estimator
