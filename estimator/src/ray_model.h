#pragma once
// Private to the estimator (not installed): the ray measurement model that
// the joint estimator, the target fusion and the Cramer-Rao bound share.
//
// Frame k has a true pose eta_k = [north, east, down, yaw, pitch, roll]
// (NED metres, radians; docs/conventions.md). The sensors report
//   eta~_k = eta_k + delta_psi * e_yaw + n_eta,  n_eta ~ N(0, Sigma_eta)   (eqs (4)-(5))
// and the camera reports the normalised image coordinates of a point X
//   z_k = pi(X, eta_k) + n_z,                    n_z ~ N(0, Sigma_z)
// with pi the pinhole projection of eq (1)'s ray, read backwards:
//   c = R_body_from_camera^T C_b^n(eta)^T (X - p_v),  pi = (c_x / c_z, c_y / c_z).
// A gimbal bearing's R_body_from_camera is built from reported pan and
// tilt a~_k = a_k + n_a, n_a ~ N(0, diag(sigma_pan^2, sigma_tilt^2)): a
// third nuisance whose Jacobian J_a = d pi / d a (MountJacobian) adds
// J_a Sigma_a J_a^T to the residual's covariance.
#include <ceres/jet.h>

#include <Eigen/Core>
#include <vector>

#include "geoloc/estimator/bearing.h"

namespace geoloc::estimator::internal {

using Pose6 = Eigen::Matrix<double, 6, 1>;  // [north, east, down, yaw, pitch, roll]
constexpr int kYawIndex = 3;
constexpr int kDownIndex = 2;

// The measured pose of a bearing with its yaw corrected by `yaw_bias_rad`.
Pose6 PoseOf(const NavMeasurement& nav, double yaw_bias_rad);
// diag(Sigma_eta) and diag(Sigma_z) of the noise model.
Pose6 PoseVariances(const MeasurementNoise& noise);
Eigen::Vector2d ImageVariances(const MeasurementNoise& noise);

// C_b^n(eta)^T (X - p_v): the point's direction in the body frame, for any
// scalar type (double or ceres::Jet).
template <typename T>
void BodyVector(const T* point, const T* pose, T* v) {
  using std::cos;
  using std::sin;
  const T dn = point[0] - pose[0], de = point[1] - pose[1], dd = point[2] - pose[2];
  // C_b^n^T = Rx(-roll) Ry(-pitch) Rz(-yaw), applied right to left.
  const T cy = cos(pose[3]), sy = sin(pose[3]);
  const T x1 = cy * dn + sy * de, y1 = -sy * dn + cy * de, z1 = dd;
  const T cp = cos(pose[4]), sp = sin(pose[4]);
  const T x2 = cp * x1 - sp * z1, z2 = sp * x1 + cp * z1;
  const T cr = cos(pose[5]), sr = sin(pose[5]);
  v[0] = x2;
  v[1] = cr * y1 + sr * z2;
  v[2] = -sr * y1 + cr * z2;
}

// pi(X, eta) for any scalar type (double or ceres::Jet). Returns false when X
// is not in front of the camera (c_z <= min_depth).
template <typename T>
bool ProjectPoint(const T* point, const T* pose, const Eigen::Matrix3d& R_camera_from_body,
                  double min_depth, T* xy) {
  T v[3];
  BodyVector(point, pose, v);
  const Eigen::Matrix3d& R = R_camera_from_body;
  const T cx = R(0, 0) * v[0] + R(0, 1) * v[1] + R(0, 2) * v[2];
  const T cyc = R(1, 0) * v[0] + R(1, 1) * v[1] + R(1, 2) * v[2];
  const T cz = R(2, 0) * v[0] + R(2, 1) * v[1] + R(2, 2) * v[2];
  if (!(cz > T(min_depth))) return false;
  xy[0] = cx / cz;
  xy[1] = cyc / cz;
  return true;
}

// pi and its Jacobians at (X, eta), by forward-mode automatic differentiation.
struct ProjectionJacobian {
  bool ok = false;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 3> d_point = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Matrix<double, 2, 6> d_pose = Eigen::Matrix<double, 2, 6>::Zero();
};
ProjectionJacobian LinearizeProjection(const Eigen::Vector3d& point, const Pose6& pose,
                                       const Eigen::Matrix3d& R_camera_from_body, double min_depth);

// The per-observation covariance of the reprojection residual with the pose
// noise marginalised by linearisation: S = Sigma_z + J_eta Sigma_eta J_eta^T
// (+ floor * I).
Eigen::Matrix2d ResidualCovariance(const ProjectionJacobian& jac, const Pose6& pose_var,
                                   const Eigen::Vector2d& image_var, double floor);

// ResidualCovariance at (point, pose) through R_camera_from_body, plus, for
// a gimbal bearing with report noise (`mount_var` not null), J_a Sigma_a
// J_a^T (MountJacobian, WithMountNoise).
Eigen::Matrix2d ResidualCovariance(const ProjectionJacobian& jac, const Pose6& pose_var,
                                   const Eigen::Vector2d& image_var, double floor,
                                   const Eigen::Vector3d& point, const Pose6& pose,
                                   const Eigen::Matrix3d& R_camera_from_body,
                                   const Eigen::Vector2d* mount_var);

// diag(Sigma_a): the variances of a gimbal's reported [pan, tilt], rad^2.
Eigen::Vector2d MountVariances(const MeasurementNoise& noise);

// J_a = d pi / d[pan, tilt] at (X, eta) for a gimbal mount R_camera_from_body
// (the transpose of R_body_from_camera), by automatic differentiation of
// the exact perturbation of bearing.h: the mount at pan + a, tilt + b is
// Rz(a) R_body_from_camera Rx(-b), so the camera-frame direction is
//   c(a, b) = Rx(b) R_camera_from_body Rz(-a) C_b^n^T (X - p_v).
// Zero when X is not in front of the camera.
Eigen::Matrix2d MountJacobian(const Eigen::Vector3d& point, const Pose6& pose,
                              const Eigen::Matrix3d& R_camera_from_body);

// S + J_a Sigma_a J_a^T: a gimbal bearing's residual covariance with the
// reported angles' noise marginalised as the pose's is.
Eigen::Matrix2d WithMountNoise(const Eigen::Matrix2d& S, const Eigen::Matrix2d& d_mount,
                               const Eigen::Vector2d& mount_var);

// Upper-triangular W with W^T W = S^-1 (whitening of a 2-D residual).
Eigen::Matrix2d SqrtInformation(const Eigen::Matrix2d& S);

// One frame of the full model (parameters theta of size P, nuisance eta_k):
// the image measurements of the frame stacked, z = pi(theta, eta_k).
struct FrameLinearization {
  Eigen::MatrixXd d_theta;    // 2m x P: d pi / d theta at the linearisation point
  Eigen::MatrixXd d_pose;     // 2m x 6: d pi / d eta_k
  Eigen::VectorXd image_var;  // 2m: diag(Sigma_z)
  // A gimbal frame whose reported angles are noisy: 2m x 2, d pi / d[pan,
  // tilt] (MountJacobian), and their variances. Empty: no mount noise.
  Eigen::MatrixXd d_mount;
  Eigen::Vector2d mount_var = Eigen::Vector2d::Zero();
};

// Fisher information of the full model with the nuisance poses eliminated
// by the Schur complement (exact for the Gaussian model linearised at the
// point given):
//   A_k = Z_k^T W_z Z_k + w_yaw e_dpsi e_dpsi^T
//   B_k = Z_k^T W_z Pi_k + w_yaw e_dpsi e_yaw^T          (P x 6)
//   D_k = W_eta + Pi_k^T W_z Pi_k                         (6 x 6)
//   J   = sum_k A_k - B_k D_k^-1 B_k^T
// which equals sum_k H_k^T S_k^-1 H_k of the marginal residual. A frame
// with mount noise has the angles eliminated first, exactly in the linear
// model: its image noise is Sigma_z + M_k Sigma_a M_k^T (M_k = d_mount, a
// full 2m x 2m block: the frame's points share the angles) and W_z its
// inverse; the angles are seen by nothing else.
struct FullModel {
  Eigen::MatrixXd reduced_information;             // J, P x P
  std::vector<Eigen::MatrixXd> B_Dinv;             // B_k D_k^-1, P x 6
  std::vector<Eigen::Matrix<double, 6, 6>> D_inv;  // D_k^-1
};
FullModel BuildFullModel(const std::vector<FrameLinearization>& frames, const Pose6& pose_var,
                         int yaw_bias_index);

// Covariance of the linear functionals f_i = C.col(i)^T theta + sum_k
// E[k].col(i)^T eta_k under the full model, given the covariance P of theta
// (J^-1, or a solver's covariance):
//   Cov = V^T P V + sum_k E_k^T D_k^-1 E_k,   V = C - sum_k B_k D_k^-1 E_k.
Eigen::MatrixXd FunctionalCovariance(const FullModel& model, const Eigen::MatrixXd& P,
                                     const Eigen::MatrixXd& C,
                                     const std::vector<Eigen::MatrixXd>& E);

}  // namespace geoloc::estimator::internal
