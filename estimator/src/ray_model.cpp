#include "ray_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace geoloc::estimator::internal {

Pose6 PoseOf(const NavMeasurement& nav, double yaw_bias_rad) {
  Pose6 p;
  p << nav.p_in_nav, nav.attitude.yaw_rad - yaw_bias_rad, nav.attitude.pitch_rad,
      nav.attitude.roll_rad;
  return p;
}

Pose6 PoseVariances(const MeasurementNoise& n) {
  Pose6 s;
  s << n.sigma_north_m, n.sigma_east_m, n.sigma_down_m, n.sigma_yaw_rad, n.sigma_pitch_rad,
      n.sigma_roll_rad;
  return s.cwiseProduct(s);
}

Eigen::Vector2d ImageVariances(const MeasurementNoise& n) {
  return {n.sigma_image_x * n.sigma_image_x, n.sigma_image_y * n.sigma_image_y};
}

ProjectionJacobian LinearizeProjection(const Eigen::Vector3d& point, const Pose6& pose,
                                       const Eigen::Matrix3d& R_camera_from_body,
                                       double min_depth) {
  using Jet = ceres::Jet<double, 9>;
  Jet x[3], q[6], xy[2];
  for (int i = 0; i < 3; ++i) x[i] = Jet(point(i), i);
  for (int i = 0; i < 6; ++i) q[i] = Jet(pose(i), 3 + i);
  ProjectionJacobian out;
  out.ok = ProjectPoint(x, q, R_camera_from_body, min_depth, xy);
  if (!out.ok) return out;
  for (int r = 0; r < 2; ++r) {
    out.xy(r) = xy[r].a;
    out.d_point.row(r) = xy[r].v.head<3>().transpose();
    out.d_pose.row(r) = xy[r].v.tail<6>().transpose();
  }
  return out;
}

Eigen::Matrix2d ResidualCovariance(const ProjectionJacobian& jac, const Pose6& pose_var,
                                   const Eigen::Vector2d& image_var, double floor) {
  Eigen::Matrix2d S = jac.d_pose * pose_var.asDiagonal() * jac.d_pose.transpose();
  S.diagonal() += image_var + Eigen::Vector2d::Constant(floor);
  return S;
}

Eigen::Vector2d MountVariances(const MeasurementNoise& n) {
  return {n.sigma_pan_rad * n.sigma_pan_rad, n.sigma_tilt_rad * n.sigma_tilt_rad};
}

Eigen::Matrix2d MountJacobian(const Eigen::Vector3d& point, const Pose6& pose,
                              const Eigen::Matrix3d& R_camera_from_body) {
  using Jet = ceres::Jet<double, 2>;
  double v[3];
  BodyVector(point.data(), pose.data(), v);
  const Jet a(0.0, 0), b(0.0, 1);  // the pan and tilt perturbations, at 0
  // Rz(-a) v, then R_camera_from_body, then Rx(b) (ray_model.h).
  const Jet u0 = cos(a) * v[0] + sin(a) * v[1];
  const Jet u1 = -sin(a) * v[0] + cos(a) * v[1];
  const Jet u2(v[2]);
  const Eigen::Matrix3d& R = R_camera_from_body;
  const Jet w0 = R(0, 0) * u0 + R(0, 1) * u1 + R(0, 2) * u2;
  const Jet w1 = R(1, 0) * u0 + R(1, 1) * u1 + R(1, 2) * u2;
  const Jet w2 = R(2, 0) * u0 + R(2, 1) * u1 + R(2, 2) * u2;
  const Jet c0 = w0;
  const Jet c1 = cos(b) * w1 - sin(b) * w2;
  const Jet c2 = sin(b) * w1 + cos(b) * w2;
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  if (!(c2.a > 0.0)) return J;
  const Jet x = c0 / c2, y = c1 / c2;
  J.row(0) = x.v.transpose();
  J.row(1) = y.v.transpose();
  return J;
}

Eigen::Matrix2d WithMountNoise(const Eigen::Matrix2d& S, const Eigen::Matrix2d& d_mount,
                               const Eigen::Vector2d& mount_var) {
  return S + d_mount * mount_var.asDiagonal() * d_mount.transpose();
}

Eigen::Matrix2d ResidualCovariance(const ProjectionJacobian& jac, const Pose6& pose_var,
                                   const Eigen::Vector2d& image_var, double floor,
                                   const Eigen::Vector3d& point, const Pose6& pose,
                                   const Eigen::Matrix3d& R_camera_from_body,
                                   const Eigen::Vector2d* mount_var) {
  const Eigen::Matrix2d S = ResidualCovariance(jac, pose_var, image_var, floor);
  if (!mount_var) return S;
  return WithMountNoise(S, MountJacobian(point, pose, R_camera_from_body), *mount_var);
}

Eigen::Matrix2d SqrtInformation(const Eigen::Matrix2d& S) {
  // S = L L^T  =>  S^-1 = L^-T L^-1, so W = L^-1 (lower) gives W^T W = S^-1.
  const Eigen::Matrix2d L = S.llt().matrixL();
  Eigen::Matrix2d W = Eigen::Matrix2d::Zero();
  W(0, 0) = 1.0 / L(0, 0);
  W(1, 1) = 1.0 / L(1, 1);
  W(1, 0) = -L(1, 0) / (L(0, 0) * L(1, 1));
  return W;
}

FullModel BuildFullModel(const std::vector<FrameLinearization>& frames, const Pose6& pose_var,
                         int yaw_bias_index) {
  FullModel m;
  if (frames.empty()) return m;
  const int P = static_cast<int>(frames.front().d_theta.cols());
  m.reduced_information = Eigen::MatrixXd::Zero(P, P);
  const Pose6 w_eta = pose_var.cwiseInverse();
  m.B_Dinv.reserve(frames.size());
  m.D_inv.reserve(frames.size());
  for (const FrameLinearization& f : frames) {
    Eigen::MatrixXd A, B;
    Eigen::Matrix<double, 6, 6> D;
    if (f.d_mount.size() == 0) {
      const Eigen::VectorXd w_z = f.image_var.cwiseInverse();
      A = f.d_theta.transpose() * w_z.asDiagonal() * f.d_theta;
      B = f.d_theta.transpose() * w_z.asDiagonal() * f.d_pose;
      D = f.d_pose.transpose() * w_z.asDiagonal() * f.d_pose;
    } else {
      // The gimbal angles eliminated first (ray_model.h): W_z the inverse
      // of Sigma_z + M Sigma_a M^T.
      Eigen::MatrixXd S_z = f.d_mount * f.mount_var.asDiagonal() * f.d_mount.transpose();
      S_z.diagonal() += f.image_var;
      const Eigen::MatrixXd W_z =
          S_z.ldlt().solve(Eigen::MatrixXd::Identity(S_z.rows(), S_z.cols()));
      A = f.d_theta.transpose() * W_z * f.d_theta;
      B = f.d_theta.transpose() * W_z * f.d_pose;
      D = f.d_pose.transpose() * W_z * f.d_pose;
    }
    A(yaw_bias_index, yaw_bias_index) += w_eta(kYawIndex);
    B(yaw_bias_index, kYawIndex) += w_eta(kYawIndex);
    D.diagonal() += w_eta;
    const Eigen::Matrix<double, 6, 6> D_inv =
        D.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
    const Eigen::MatrixXd B_Dinv = B * D_inv;
    m.reduced_information += A - B_Dinv * B.transpose();
    m.B_Dinv.push_back(B_Dinv);
    m.D_inv.push_back(D_inv);
  }
  m.reduced_information = 0.5 * (m.reduced_information + m.reduced_information.transpose());
  return m;
}

Eigen::MatrixXd FunctionalCovariance(const FullModel& model, const Eigen::MatrixXd& P,
                                     const Eigen::MatrixXd& C,
                                     const std::vector<Eigen::MatrixXd>& E) {
  Eigen::MatrixXd V = C;
  Eigen::MatrixXd nuisance = Eigen::MatrixXd::Zero(C.cols(), C.cols());
  for (size_t k = 0; k < model.D_inv.size() && k < E.size(); ++k) {
    if (E[k].size() == 0) continue;
    V -= model.B_Dinv[k] * E[k];
    nuisance += E[k].transpose() * model.D_inv[k] * E[k];
  }
  Eigen::MatrixXd cov = V.transpose() * P * V + nuisance;
  return 0.5 * (cov + cov.transpose());
}

}  // namespace geoloc::estimator::internal
