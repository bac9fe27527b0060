#include "geoloc/estimator/target_fusion.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include "geoloc/estimator/target_geolocation.h"
#include "ray_model.h"
#include "solver_summary.h"

namespace geoloc::estimator {

const char* TargetAltitudeModeName(TargetAltitudeMode mode) {
  return mode == TargetAltitudeMode::kGoiPlane ? "goi_plane" : "free";
}

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

std::string TargetFusionOptions::Check() const {
  if (loss != RobustLoss::kNone && !(robust_loss_scale > 0.0 && std::isfinite(robust_loss_scale))) {
    return "TargetFusionOptions.robust_loss_scale must be finite and > 0";
  }
  if (weight_updates < 1) return "TargetFusionOptions.weight_updates must be >= 1";
  if (max_solver_iterations < 1) return "TargetFusionOptions.max_solver_iterations must be >= 1";
  if (!(min_depth_m > 0.0)) return "TargetFusionOptions.min_depth_m must be > 0";
  if (!(covariance_floor > 0.0)) return "TargetFusionOptions.covariance_floor must be > 0";
  if (!(outlier_weight >= 0.0 && outlier_weight <= 1.0)) {
    return "TargetFusionOptions.outlier_weight must be in [0, 1]";
  }
  return "";
}

namespace {

struct TargetReprojection {
  Eigen::Vector2d z;
  internal::Pose6 pose;  // measured, yaw corrected by delta psi hat
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  Eigen::Matrix3d R_camera_from_body;
  bool gimbal_noise = false;  // a gimbal bearing with noisy reported angles (ray_model.h)

  template <typename T>
  bool operator()(const T* t, T* r) const {
    T q[6];
    for (int i = 0; i < 6; ++i) q[i] = T(pose(i));
    T xy[2];
    if (!internal::ProjectPoint(t, q, R_camera_from_body, 1e-6, xy)) return false;
    const T e0 = T(z(0)) - xy[0], e1 = T(z(1)) - xy[1];
    r[0] = W(0, 0) * e0;
    r[1] = W(1, 0) * e0 + W(1, 1) * e1;
    return true;
  }
};

ceres::LossFunction* MakeLoss(const TargetFusionOptions& o) {
  switch (o.loss) {
    case RobustLoss::kNone:
      return nullptr;
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(o.robust_loss_scale);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(o.robust_loss_scale);
  }
  return nullptr;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The fusion's start (eq (17)): north and east the per-coordinate median of
// the single shots, down the calibration's GOI down. (*shot_ok)[i] is 1
// where bearing i's single shot met the GOI plane from a finite image
// point. False, `t` unset, when none did.
bool MedianSingleShot(const std::vector<Bearing>& target_bearings,
                      const Eigen::Matrix3d& R_body_from_camera, const GoiCalibration& calibration,
                      std::vector<int>* shot_ok, double t[3]) {
  std::vector<double> north, east;
  shot_ok->assign(target_bearings.size(), 0);
  for (size_t i = 0; i < target_bearings.size(); ++i) {
    const TargetFix shot =
        LocateTargetSingleShot(target_bearings[i], R_body_from_camera, calibration);
    if (shot.status != Status::kOk || !target_bearings[i].xy_image.allFinite()) continue;
    (*shot_ok)[i] = 1;
    north.push_back(shot.p_in_nav.x());
    east.push_back(shot.p_in_nav.y());
  }
  if (north.empty()) return false;
  t[0] = Median(north);
  t[1] = Median(east);
  t[2] = calibration.goi_down_m();
  return true;
}

// Ceres' settings for each reweighted solve: dense QR, tight tolerances,
// silent, one thread (the result does not depend on the machine).
ceres::Solver::Options SolverOptions(const TargetFusionOptions& options) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_solver_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  return so;
}

// S_k, a bearing's residual covariance at the target t.
using ResidualCovarianceFn = std::function<Eigen::Matrix2d(
    const TargetReprojection&, const internal::ProjectionJacobian&, const Eigen::Vector3d&)>;

// options.weight_updates solves of `problem` from `t`, each after setting
// every bearing's weight W to the square-root information of its S_k at
// the current t (iteratively reweighted). Adds up out.final_cost,
// solver_iterations and solver_termination; kOk, or kNoConvergence with its
// *message when a solve gives no usable, finite solution.
Status SolveReweighted(const std::vector<TargetReprojection*>& functors,
                       const TargetFusionOptions& options,
                       const ResidualCovarianceFn& residual_covariance, ceres::Problem& problem,
                       double t[3], FusedTarget& out, std::string* message) {
  const ceres::Solver::Options so = SolverOptions(options);
  for (int pass = 0; pass < options.weight_updates; ++pass) {
    const Eigen::Vector3d tv(t[0], t[1], t[2]);
    for (TargetReprojection* f : functors) {
      const internal::ProjectionJacobian jac =
          internal::LinearizeProjection(tv, f->pose, f->R_camera_from_body, 1e-6);
      if (jac.ok) f->W = internal::SqrtInformation(residual_covariance(*f, jac, tv));
    }
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.final_cost = summary.final_cost;
    out.solver_iterations += internal::IterationsOf(summary);
    out.solver_termination = internal::TerminationOf(summary);
    // IsSolutionUsable() also accepts NO_CONVERGENCE (the iteration cap);
    // that case is told apart at the end.
    if (!summary.IsSolutionUsable() || !std::isfinite(t[0]) || !std::isfinite(t[1]) ||
        !std::isfinite(t[2])) {
      *message = "Ceres found no usable solution: " + summary.message;
      return Status::kNoConvergence;
    }
  }
  return Status::kOk;
}

// The fused target's covariance at the solution `tv`: the inverse of the
// robust-weighted information over the free coordinates (north, east, and
// down in kFree), plus the calibration's covariance carried through the
// implicit function's Jacobian d t / d [delta psi, GOI down]. Fills
// out.weights, out.outliers, out.covariance_given_calibration and
// out.covariance; kOk, or the failure with its *message.
Status FusionCovariance(const std::vector<TargetReprojection*>& functors, const Eigen::Vector3d& tv,
                        const TargetFusionOptions& options,
                        const ResidualCovarianceFn& residual_covariance,
                        const Eigen::Matrix2d& calibration_covariance, FusedTarget& out,
                        std::string* message) {
  const bool free_down = options.altitude == TargetAltitudeMode::kFree;
  const std::unique_ptr<ceres::LossFunction> loss(MakeLoss(options));
  const int nf = free_down ? 3 : 2;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> cross = Eigen::Matrix<double, 3, 2>::Zero();  // sum w H^T S^-1 C
  for (const TargetReprojection* f : functors) {
    const internal::ProjectionJacobian jac =
        internal::LinearizeProjection(tv, f->pose, f->R_camera_from_body, 1e-9);
    if (!jac.ok) {
      *message = "the target ended behind a camera";
      return Status::kNoConvergence;
    }
    const Eigen::Matrix2d S = residual_covariance(*f, jac, tv);
    const Eigen::Matrix2d S_inv = S.inverse();
    const Eigen::Vector2d r = f->z - jac.xy;
    double w = 1.0;
    if (loss) {
      double rho[3];
      loss->Evaluate(r.dot(S_inv * r), rho);
      w = rho[1];
    }
    out.weights.push_back(w);
    if (w < options.outlier_weight) ++out.outliers;
    Eigen::Matrix<double, 2, 2> C;  // d pi / d [delta psi, goi down]
    C.col(0) = -jac.d_pose.col(internal::kYawIndex);
    C.col(1) = free_down ? Eigen::Vector2d::Zero() : Eigen::Vector2d(jac.d_point.col(2));
    info += w * jac.d_point.transpose() * S_inv * jac.d_point;
    cross += w * jac.d_point.transpose() * S_inv * C;
  }
  const Eigen::MatrixXd info_free = info.topLeftCorner(nf, nf);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(info_free);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 0.0) || hi / lo > 1e14) {
    std::ostringstream m;
    m << "the target's information matrix is singular (eigenvalues " << lo << " .. " << hi
      << "); in kFree the views must triangulate the target";
    *message = m.str();
    return Status::kSingularNormalMatrix;
  }
  const Eigen::MatrixXd P = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                            eig.eigenvectors().transpose();
  Eigen::Matrix<double, 3, 2> G = Eigen::Matrix<double, 3, 2>::Zero();  // d t / d cal
  G.topRows(nf) = -P * cross.topRows(nf);
  if (!free_down) G(2, 1) = 1.0;
  out.covariance_given_calibration.setZero();
  out.covariance_given_calibration.topLeftCorner(nf, nf) = P;
  out.covariance = out.covariance_given_calibration + G * calibration_covariance * G.transpose();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return Status::kOk;
}

}  // namespace

FusedTarget FuseTarget(const std::vector<Bearing>& target_bearings,
                       const Eigen::Matrix3d& R_body_from_camera, const MeasurementNoise& noise,
                       const GoiCalibration& calibration,
                       const Eigen::Matrix2d& calibration_covariance,
                       const TargetFusionOptions& options) {
  FusedTarget out;
  auto fail = [&out](Status s, const std::string& m) {
    out.status = s;
    out.message = "target fusion: " + m;
    return out;
  };
  std::string bad = options.Check();
  if (bad.empty()) bad = noise.Check();
  if (!bad.empty()) return fail(Status::kInvalidInput, bad);
  if (!std::isfinite(calibration.yaw_bias_rad) || !std::isfinite(calibration.goi_down_m()) ||
      !calibration_covariance.allFinite()) {
    return fail(Status::kInvalidInput, "the calibration and its covariance must be finite");
  }
  const bool free_down = options.altitude == TargetAltitudeMode::kFree;
  const internal::Pose6 pose_var = internal::PoseVariances(noise);
  const Eigen::Vector2d image_var = internal::ImageVariances(noise);
  const Eigen::Vector2d mount_var = internal::MountVariances(noise);
  // S_k at the target t: the pose noise's, and a gimbal bearing's report noise.
  auto residual_covariance = [&](const TargetReprojection& f,
                                 const internal::ProjectionJacobian& jac,
                                 const Eigen::Vector3d& t) {
    return internal::ResidualCovariance(jac, pose_var, image_var, options.covariance_floor, t,
                                        f.pose, f.R_camera_from_body,
                                        f.gimbal_noise ? &mount_var : nullptr);
  };

  // Start: the per-coordinate median of the single shots (eq (17)).
  std::vector<int> shot_ok;
  double t[3];
  if (!MedianSingleShot(target_bearings, R_body_from_camera, calibration, &shot_ok, t)) {
    out.bearings_rejected = static_cast<int>(target_bearings.size());
    return fail(Status::kTooFewBearings, "no target bearing meets the GOI plane (eq (17))");
  }
  out.initial_in_nav = Eigen::Vector3d(t[0], t[1], t[2]);

  ceres::Problem problem;
  std::vector<TargetReprojection*> functors;
  std::vector<ceres::ResidualBlockId> ids;
  for (size_t i = 0; i < target_bearings.size(); ++i) {
    const Bearing& b = target_bearings[i];
    const internal::Pose6 pose = internal::PoseOf(b.nav, calibration.yaw_bias_rad);
    const Eigen::Matrix3d R_camera_from_body = MountOf(b, R_body_from_camera).transpose();
    if (!shot_ok[i] || !pose.allFinite() ||
        !internal::LinearizeProjection(out.initial_in_nav, pose, R_camera_from_body,
                                       options.min_depth_m)
             .ok) {
      ++out.bearings_rejected;
      continue;
    }
    auto* f = new TargetReprojection{b.xy_image, pose, Eigen::Matrix2d::Identity(),
                                     R_camera_from_body, TakesGimbalNoise(b, noise)};
    functors.push_back(f);
    out.used_index.push_back(static_cast<int>(i));
    ids.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<TargetReprojection, 2, 3>(f), MakeLoss(options), t));
  }
  out.bearings_used = static_cast<int>(functors.size());
  if (out.bearings_used < (free_down ? 2 : 1)) {
    return fail(Status::kTooFewBearings, "needs " + std::to_string(free_down ? 2 : 1) +
                                             " usable target bearings; got " +
                                             std::to_string(out.bearings_used));
  }
  if (!free_down) problem.SetManifold(t, new ceres::SubsetManifold(3, {2}));

  std::string message;
  if (const Status st =
          SolveReweighted(functors, options, residual_covariance, problem, t, out, &message);
      st != Status::kOk) {
    return fail(st, message);
  }

  // Covariance by the robust-weighted information and the implicit function.
  const Eigen::Vector3d tv(t[0], t[1], t[2]);
  if (const Status st = FusionCovariance(functors, tv, options, residual_covariance,
                                         calibration_covariance, out, &message);
      st != Status::kOk) {
    return fail(st, message);
  }
  out.p_in_nav = tv;
  if (out.solver_termination == SolverTermination::kNoConvergence) {
    out.status = Status::kIterationLimit;
    out.message = internal::IterationLimitMessage("target fusion", options.max_solver_iterations,
                                                  options.weight_updates, out.final_cost, "fix");
  }
  return out;
}

}  // namespace geoloc::estimator
