#include "geoloc/estimator/cramer_rao.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ray_model.h"

namespace geoloc::estimator {

std::string CramerRaoOptions::Check() const {
  if (!(min_depth_m > 0.0)) return "CramerRaoOptions.min_depth_m must be > 0";
  return "";
}

namespace {
CramerRaoBound Fail(Status status, const std::string& message) {
  CramerRaoBound b;
  b.status = status;
  b.message = "Cramer-Rao bound: " + message;
  return b;
}
}  // namespace

CramerRaoBound ComputeCramerRaoBound(const std::vector<CrlbFrame>& frames,
                                     const std::vector<CrlbPoint>& points,
                                     const Eigen::Matrix3d& R_body_from_camera,
                                     const MeasurementNoise& noise,
                                     const CramerRaoOptions& options) {
  if (std::string bad = options.Check(); !bad.empty()) return Fail(Status::kInvalidInput, bad);
  if (std::string bad = noise.Check(); !bad.empty()) return Fail(Status::kInvalidInput, bad);
  const internal::Pose6 pose_var = internal::PoseVariances(noise);
  const Eigen::Vector2d image_var = internal::ImageVariances(noise);
  // The gimbal's report noise may be 0 (exact angles): it is not a
  // nuisance with an information of its own but a term of the image noise.
  const Eigen::Vector2d mount_var = internal::MountVariances(noise);
  if (!(pose_var.minCoeff() > 0.0 && image_var.minCoeff() > 0.0)) {
    return Fail(Status::kInvalidInput,
                "every sigma of the noise model but the gimbal's must be > 0");
  }
  if (points.empty()) return Fail(Status::kInvalidInput, "no points");

  CramerRaoBound out;
  int P = 0;
  for (size_t j = 0; j < points.size(); ++j) {
    out.point_offset.push_back(P);
    P += (j > 0 && points[j].down_tied_to_goi) ? 2 : 3;
  }
  out.yaw_bias_index = P++;
  // Point j = M_j theta.
  std::vector<Eigen::MatrixXd> M(points.size(), Eigen::MatrixXd::Zero(3, P));
  for (size_t j = 0; j < points.size(); ++j) {
    M[j](0, out.point_offset[j]) = 1.0;
    M[j](1, out.point_offset[j] + 1) = 1.0;
    M[j](2, (j > 0 && points[j].down_tied_to_goi) ? 2 : out.point_offset[j] + 2) = 1.0;
  }

  const Eigen::Matrix3d R_fixed_camera_from_body = R_body_from_camera.transpose();
  std::vector<internal::FrameLinearization> lin;
  std::vector<Eigen::MatrixXd> E;  // h's nuisance weights
  std::vector<int> goi_frames;
  for (size_t k = 0; k < frames.size(); ++k) {
    const CrlbFrame& f = frames[k];
    if (f.points_seen.empty()) continue;
    const internal::Pose6 pose = internal::PoseOf(f.true_nav, 0.0);
    const Eigen::Matrix3d R_camera_from_body =
        f.R_body_from_camera ? Eigen::Matrix3d(f.R_body_from_camera->transpose())
                             : R_fixed_camera_from_body;
    const int m = static_cast<int>(f.points_seen.size());
    internal::FrameLinearization fl;
    fl.d_theta = Eigen::MatrixXd::Zero(2 * m, P);
    fl.d_pose = Eigen::MatrixXd::Zero(2 * m, 6);
    fl.image_var = Eigen::VectorXd(2 * m);
    // A gimbal frame: its reported angles' noise moves every point it sees.
    const bool gimbal_noise = f.R_body_from_camera.has_value() && noise.HasGimbalNoise();
    if (gimbal_noise) {
      fl.d_mount = Eigen::MatrixXd::Zero(2 * m, 2);
      fl.mount_var = mount_var;
    }
    bool sees_goi = false;
    for (int i = 0; i < m; ++i) {
      const int j = f.points_seen[i];
      if (j < 0 || j >= static_cast<int>(points.size())) {
        return Fail(Status::kInvalidInput, "frame " + std::to_string(k) + " sees point " +
                                               std::to_string(j) + ", which does not exist");
      }
      sees_goi |= (j == 0);
      Eigen::Vector3d X = points[j].p_in_nav;
      if (j > 0 && points[j].down_tied_to_goi) X.z() = points[0].p_in_nav.z();
      const internal::ProjectionJacobian jac =
          internal::LinearizeProjection(X, pose, R_camera_from_body, options.min_depth_m);
      if (!jac.ok) {
        std::ostringstream msg;
        msg << "point " << j << " is behind the camera of frame " << k
            << " (t = " << f.true_nav.time_s << " s)";
        return Fail(Status::kInvalidInput, msg.str());
      }
      const Eigen::MatrixXd d_point = jac.d_point;  // dynamic: GCC 12 misreads the mixed product
      fl.d_theta.middleRows(2 * i, 2).noalias() = d_point * M[j];
      fl.d_pose.middleRows(2 * i, 2) = jac.d_pose;
      fl.image_var.segment(2 * i, 2) = image_var;
      if (gimbal_noise) {
        fl.d_mount.middleRows(2 * i, 2) = internal::MountJacobian(X, pose, R_camera_from_body);
      }
      ++out.observations_used;
    }
    lin.push_back(std::move(fl));
    goi_frames.push_back(sees_goi ? 1 : 0);
    ++out.frames_used;
  }
  if (out.frames_used == 0) return Fail(Status::kTooFewBearings, "no frame sees a point");

  const internal::FullModel model = internal::BuildFullModel(lin, pose_var, out.yaw_bias_index);
  out.information = model.reduced_information;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(out.information);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 0.0) || hi / lo > 1e14) {
    std::ostringstream msg;
    msg << "the Fisher information is singular (eigenvalues " << lo << " .. " << hi
        << "): the views do not determine the points and delta psi";
    return Fail(Status::kSingularNormalMatrix, msg.str());
  }
  out.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                   eig.eigenvectors().transpose();
  for (size_t j = 0; j < points.size(); ++j) {
    out.point_covariance_ned.push_back(M[j] * out.covariance * M[j].transpose());
  }

  // [GOI n, e, d, delta psi, h] as functionals of the full model.
  const int n_goi = std::count(goi_frames.begin(), goi_frames.end(), 1);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(P, 5);
  for (int i = 0; i < 3; ++i) C(i, i) = 1.0;
  C(out.yaw_bias_index, 3) = 1.0;
  C(2, 4) = -1.0;  // h = mean down_k - goi down
  E.resize(lin.size());
  for (size_t k = 0; k < lin.size(); ++k) {
    E[k] = Eigen::MatrixXd::Zero(6, 5);
    if (goi_frames[k] && n_goi > 0) E[k](internal::kDownIndex, 4) = 1.0 / n_goi;
  }
  out.goi_yaw_h_covariance = internal::FunctionalCovariance(model, out.covariance, C, E);
  out.yaw_bias_sigma_rad = std::sqrt(out.goi_yaw_h_covariance(3, 3));
  out.h_sigma_m = std::sqrt(std::max(0.0, out.goi_yaw_h_covariance(4, 4)));
  return out;
}

CramerRaoBound ComputeGoiCramerRaoBound(const std::vector<CrlbFrame>& goi_frames,
                                        const Eigen::Vector3d& goi_in_nav,
                                        const Eigen::Matrix3d& R_body_from_camera,
                                        const MeasurementNoise& noise,
                                        const CramerRaoOptions& options) {
  std::vector<CrlbFrame> frames = goi_frames;
  for (CrlbFrame& f : frames) f.points_seen = {0};
  CrlbPoint goi;
  goi.p_in_nav = goi_in_nav;
  return ComputeCramerRaoBound(frames, {goi}, R_body_from_camera, noise, options);
}

CramerRaoBound ComputeGoiCramerRaoBound(const std::vector<NavMeasurement>& true_poses,
                                        const Eigen::Vector3d& goi_in_nav,
                                        const Eigen::Matrix3d& R_body_from_camera,
                                        const MeasurementNoise& noise,
                                        const CramerRaoOptions& options) {
  std::vector<CrlbFrame> frames;
  frames.reserve(true_poses.size());
  for (const NavMeasurement& nav : true_poses) frames.push_back({nav, {0}, std::nullopt});
  CrlbPoint goi;
  goi.p_in_nav = goi_in_nav;
  return ComputeCramerRaoBound(frames, {goi}, R_body_from_camera, noise, options);
}

}  // namespace geoloc::estimator
