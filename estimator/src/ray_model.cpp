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
    const Eigen::VectorXd w_z = f.image_var.cwiseInverse();
    Eigen::MatrixXd A = f.d_theta.transpose() * w_z.asDiagonal() * f.d_theta;
    A(yaw_bias_index, yaw_bias_index) += w_eta(kYawIndex);
    Eigen::MatrixXd B = f.d_theta.transpose() * w_z.asDiagonal() * f.d_pose;
    B(yaw_bias_index, kYawIndex) += w_eta(kYawIndex);
    Eigen::Matrix<double, 6, 6> D = f.d_pose.transpose() * w_z.asDiagonal() * f.d_pose;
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
