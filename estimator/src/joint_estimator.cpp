#include "geoloc/estimator/joint_estimator.h"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "ray_model.h"
#include "solver_summary.h"

namespace geoloc::estimator {

std::string JointEstimatorOptions::Check() const {
  if (weight_updates < 1) return "JointEstimatorOptions.weight_updates must be >= 1";
  if (max_solver_iterations < 1) return "JointEstimatorOptions.max_solver_iterations must be >= 1";
  if (!(function_tolerance > 0.0) || !(gradient_tolerance > 0.0) || !(parameter_tolerance > 0.0)) {
    return "JointEstimatorOptions tolerances must be > 0";
  }
  if (!(robust_loss_scale >= 0.0) || !std::isfinite(robust_loss_scale)) {
    return "JointEstimatorOptions.robust_loss_scale must be finite and >= 0";
  }
  if (!(min_depth_m > 0.0)) return "JointEstimatorOptions.min_depth_m must be > 0";
  if (!(covariance_floor > 0.0)) return "JointEstimatorOptions.covariance_floor must be > 0";
  return "";
}

double JointEstimate::yaw_bias_sigma_rad() const {
  return std::sqrt(std::max(0.0, covariance(3, 3)));
}
double JointEstimate::h_sigma_m() const { return std::sqrt(std::max(0.0, covariance(4, 4))); }

namespace {

// The whitened reprojection residual W_k r_k(g, dpsi) of one bearing.
struct GoiReprojection {
  Eigen::Vector2d z;
  internal::Pose6 pose;  // measured, yaw uncorrected
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  Eigen::Matrix3d R_camera_from_body;
  // A gimbal bearing whose reported angles are noisy (TakesGimbalNoise):
  // S_k takes their J_a Sigma_a J_a^T (ray_model.h).
  bool gimbal_noise = false;

  template <typename T>
  bool operator()(const T* g, const T* yaw_bias, T* r) const {
    T q[6];
    for (int i = 0; i < 6; ++i) q[i] = T(pose(i));
    q[3] -= yaw_bias[0];
    T xy[2];
    if (!internal::ProjectPoint(g, q, R_camera_from_body, 1e-6, xy)) return false;
    const T e0 = T(z(0)) - xy[0], e1 = T(z(1)) - xy[1];
    r[0] = W(0, 0) * e0;
    r[1] = W(1, 0) * e0 + W(1, 1) * e1;
    return true;
  }
};

JointEstimate Fail(JointEstimate r, Status status, const std::string& message) {
  r.status = status;
  r.message = "joint estimator: " + message;
  return r;
}

}  // namespace

JointEstimate EstimateJoint(const std::vector<Bearing>& bearings,
                            const Eigen::Matrix3d& R_body_from_camera,
                            const MeasurementNoise& noise, const GoiCalibration& initial,
                            const JointEstimatorOptions& options) {
  JointEstimate out;
  out.initial = initial;
  std::string bad = options.Check();
  if (bad.empty()) bad = noise.Check();
  if (!bad.empty()) return Fail(out, Status::kInvalidInput, bad);
  if (!std::isfinite(initial.yaw_bias_rad) || !std::isfinite(initial.goi_down_m()) ||
      !initial.goi_ne_m.allFinite()) {
    return Fail(out, Status::kInvalidInput, "the initial calibration must be finite");
  }
  // A zero sigma would make D_k singular in the h covariance; floor it.
  const internal::Pose6 pose_var =
      internal::PoseVariances(noise).cwiseMax(internal::Pose6::Constant(1e-20));
  const Eigen::Vector2d image_var = internal::ImageVariances(noise);
  const internal::Pose6 raw_pose_var = internal::PoseVariances(noise);
  const Eigen::Vector2d mount_var = internal::MountVariances(noise);
  // S_k of a bearing at (X, eta) through the mount R_camera_from_body.
  auto residual_covariance = [&](const GoiReprojection& f, const internal::ProjectionJacobian& jac,
                                 const Eigen::Vector3d& X, const internal::Pose6& eta,
                                 const Eigen::Matrix3d& R_camera_from_body) {
    return internal::ResidualCovariance(jac, pose_var, image_var, options.covariance_floor, X, eta,
                                        R_camera_from_body, f.gimbal_noise ? &mount_var : nullptr);
  };

  double g[3] = {initial.goi_ne_m.x(), initial.goi_ne_m.y(), initial.goi_down_m()};
  double yaw_bias = initial.yaw_bias_rad;

  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  std::vector<GoiReprojection*> functors;
  std::vector<const Bearing*> used;
  functors.reserve(bearings.size());
  for (const Bearing& b : bearings) {
    const internal::Pose6 pose = internal::PoseOf(b.nav, 0.0);
    internal::Pose6 corrected = pose;
    corrected(internal::kYawIndex) -= yaw_bias;
    const Eigen::Matrix3d R_camera_from_body = MountOf(b, R_body_from_camera).transpose();
    if (!b.xy_image.allFinite() || !pose.allFinite() ||
        !internal::LinearizeProjection(Eigen::Vector3d(g[0], g[1], g[2]), corrected,
                                       R_camera_from_body, options.min_depth_m)
             .ok) {
      ++out.bearings_rejected;
      continue;
    }
    auto* f = new GoiReprojection{b.xy_image, pose, Eigen::Matrix2d::Identity(), R_camera_from_body,
                                  TakesGimbalNoise(b, noise)};
    functors.push_back(f);
    used.push_back(&b);
    ceres::LossFunction* loss = options.robust_loss_scale > 0.0
                                    ? new ceres::CauchyLoss(options.robust_loss_scale)
                                    : nullptr;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GoiReprojection, 2, 3, 1>(f), loss, g,
                             &yaw_bias);
  }
  out.bearings_used = static_cast<int>(used.size());
  if (out.bearings_used < 2) {
    std::ostringstream m;
    m << "needs at least 2 bearings with the GOI in front of the camera; got " << out.bearings_used
      << " of " << bearings.size();
    return Fail(out, Status::kTooFewBearings, m.str());
  }
  if (!options.estimate_goi_down) {
    problem.SetManifold(g, new ceres::SubsetManifold(3, {2}));
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options.max_solver_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;

  for (int pass = 0; pass < options.weight_updates; ++pass) {
    // S_k at the current estimate (eq (8)'s A Q1 A^T + B Q2 B^T, in the image).
    const Eigen::Vector3d gv(g[0], g[1], g[2]);
    for (GoiReprojection* f : functors) {
      internal::Pose6 q = f->pose;
      q(internal::kYawIndex) -= yaw_bias;
      const internal::ProjectionJacobian jac =
          internal::LinearizeProjection(gv, q, f->R_camera_from_body, 1e-6);
      if (jac.ok) {
        f->W =
            internal::SqrtInformation(residual_covariance(*f, jac, gv, q, f->R_camera_from_body));
      }
    }
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (pass == 0) out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    out.solver_iterations += internal::IterationsOf(summary);
    out.solver_termination = internal::TerminationOf(summary);
    // IsSolutionUsable() also accepts NO_CONVERGENCE (the iteration cap);
    // that case is told apart after the covariance, below.
    if (!summary.IsSolutionUsable() || !std::isfinite(yaw_bias) || !std::isfinite(g[0]) ||
        !std::isfinite(g[1]) || !std::isfinite(g[2])) {
      return Fail(out, Status::kNoConvergence,
                  "Ceres found no usable solution: " + summary.message);
    }
  }

  // The solver's covariance of [g, dpsi] at the optimum.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.apply_loss_function = true;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {g, g}, {g, &yaw_bias}, {&yaw_bias, &yaw_bias}};
  if (!covariance.Compute(blocks, &problem)) {
    return Fail(out, Status::kSingularNormalMatrix,
                "the information matrix of [g, delta psi] is rank deficient: the bearings do "
                "not separate the GOI position from the yaw bias");
  }
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  {
    double gg[9], gy[3], yy[1];
    covariance.GetCovarianceBlock(g, g, gg);
    covariance.GetCovarianceBlock(g, &yaw_bias, gy);
    covariance.GetCovarianceBlock(&yaw_bias, &yaw_bias, yy);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P(i, j) = gg[3 * i + j];
      P(i, 3) = P(3, i) = gy[i];
    }
    P(3, 3) = yy[0];
  }

  // Second-order bias correction of the estimate (the analytical bias of a
  // nonlinear least-squares estimator, Box 1971): at the truth the score
  // sum_k H_k^T S_k^-1 r_k has a non-zero mean at O(sigma^2) because H_k,
  // S_k and pi are evaluated at the noisy measured pose. Its mean is
  // evaluated at the estimate (theta^, the ML-smoothed poses as the truth)
  // with the sigma points eta^ +- sigma_i e_i, and theta^ -= P * mean score.
  // A gimbal bearing with report noise has its angles smoothed and sigma
  // pointed the same way, a^ +- sigma_a e_i (the mount at a^ + d is
  // PerturbGimbalMount's, bearing.h).
  if (options.second_order_bias_correction) {
    const Eigen::Vector3d g0(g[0], g[1], g[2]);
    Eigen::Vector4d score = Eigen::Vector4d::Zero();
    for (const GoiReprojection* f : functors) {
      internal::Pose6 q = f->pose;
      q(internal::kYawIndex) -= yaw_bias;
      const internal::ProjectionJacobian jac =
          internal::LinearizeProjection(g0, q, f->R_camera_from_body, 1e-9);
      if (!jac.ok) continue;
      const Eigen::Matrix2d S = residual_covariance(*f, jac, g0, q, f->R_camera_from_body);
      const internal::Pose6 truth =
          q + pose_var.asDiagonal() * (jac.d_pose.transpose() * S.ldlt().solve(f->z - jac.xy));
      // The mount at the smoothed angles, and at the angles d off them.
      Eigen::Vector2d mount_truth = Eigen::Vector2d::Zero();  // a^ - a~
      if (f->gimbal_noise) {
        mount_truth = mount_var.asDiagonal() *
                      (internal::MountJacobian(g0, q, f->R_camera_from_body).transpose() *
                       S.ldlt().solve(f->z - jac.xy));
      }
      auto mount_at = [&](const Eigen::Vector2d& d) -> Eigen::Matrix3d {
        if (!f->gimbal_noise) return f->R_camera_from_body;
        return PerturbGimbalMount(f->R_camera_from_body.transpose(), d(0), d(1)).transpose();
      };
      const Eigen::Matrix3d R_truth = mount_at(mount_truth);
      const internal::ProjectionJacobian at_truth =
          internal::LinearizeProjection(g0, truth, R_truth, 1e-9);
      if (!at_truth.ok) continue;
      auto add_score = [&](const internal::Pose6& measured, const Eigen::Matrix3d& R_measured) {
        const internal::ProjectionJacobian j =
            internal::LinearizeProjection(g0, measured, R_measured, 1e-9);
        if (!j.ok) return;
        Eigen::Matrix<double, 2, 4> H;
        H << j.d_point, -j.d_pose.col(internal::kYawIndex);
        const Eigen::Matrix2d Sm = residual_covariance(*f, j, g0, measured, R_measured);
        score += 0.5 * H.transpose() * Sm.ldlt().solve(at_truth.xy - j.xy);
      };
      for (int i = 0; i < 6; ++i) {
        if (!(raw_pose_var(i) > 0.0)) continue;
        for (double sign : {-1.0, 1.0}) {
          internal::Pose6 measured = truth;
          measured(i) += sign * std::sqrt(raw_pose_var(i));
          add_score(measured, R_truth);
        }
      }
      for (int i = 0; i < 2 && f->gimbal_noise; ++i) {
        if (!(mount_var(i) > 0.0)) continue;
        for (double sign : {-1.0, 1.0}) {
          Eigen::Vector2d d = mount_truth;
          d(i) += sign * std::sqrt(mount_var(i));
          add_score(truth, mount_at(d));
        }
      }
    }
    const Eigen::Vector4d step = P * score;
    if (step.allFinite()) {
      for (int i = 0; i < 3; ++i) g[i] -= step(i);
      yaw_bias -= step(3);
    }
  }

  // h from the ML-smoothed UAV altitudes, and the functional covariance.
  const Eigen::Vector3d gv(g[0], g[1], g[2]);
  const int n = out.bearings_used;
  std::vector<internal::FrameLinearization> frames;
  frames.reserve(n);
  double sum_down = 0.0;
  for (const GoiReprojection* f : functors) {
    internal::Pose6 q = f->pose;
    q(internal::kYawIndex) -= yaw_bias;
    const internal::ProjectionJacobian jac =
        internal::LinearizeProjection(gv, q, f->R_camera_from_body, 1e-9);
    if (!jac.ok) {
      return Fail(out, Status::kNoConvergence,
                  "the GOI estimate ended behind a camera; check the initialisation");
    }
    const Eigen::Matrix2d S = residual_covariance(*f, jac, gv, q, f->R_camera_from_body);
    const Eigen::Vector2d r = f->z - jac.xy;
    const internal::Pose6 smoothed =
        q + pose_var.asDiagonal() * (jac.d_pose.transpose() * S.ldlt().solve(r));
    sum_down += smoothed(internal::kDownIndex);
    internal::FrameLinearization fl;
    fl.d_theta.resize(2, 4);
    fl.d_theta << jac.d_point, -jac.d_pose.col(internal::kYawIndex);
    fl.d_pose = jac.d_pose;
    fl.image_var = image_var + Eigen::Vector2d::Constant(options.covariance_floor);
    if (f->gimbal_noise) {
      fl.d_mount = internal::MountJacobian(gv, q, f->R_camera_from_body);
      fl.mount_var = mount_var;
    }
    frames.push_back(std::move(fl));
  }
  const internal::FullModel model = internal::BuildFullModel(frames, pose_var, 3);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(4, 5);
  C.leftCols<4>().setIdentity();
  C(2, 4) = -1.0;
  std::vector<Eigen::MatrixXd> E(n, Eigen::MatrixXd::Zero(6, 5));
  for (Eigen::MatrixXd& e : E) e(internal::kDownIndex, 4) = 1.0 / n;
  out.covariance = internal::FunctionalCovariance(model, P, C, E);

  out.goi_in_nav = gv;
  out.calibration.yaw_bias_rad = yaw_bias;
  out.calibration.goi_ne_m = gv.head<2>();
  out.calibration.reference_down_m = sum_down / n;
  out.calibration.h_m = out.calibration.reference_down_m - gv.z();
  if (out.solver_termination == SolverTermination::kNoConvergence) {
    // Everything above is filled in at the point where Ceres stopped, which
    // is not the minimum of sum_k r_k^T S_k^-1 r_k: usable, not kOk.
    out.status = Status::kIterationLimit;
    out.message =
        internal::IterationLimitMessage("joint estimator", options.max_solver_iterations,
                                        options.weight_updates, out.final_cost, "estimate");
  }
  return out;
}

namespace {

// EstimateJoint from the paper's calibration, or the paper's failure.
JointEstimate FromPaper(CalibrationResult paper, const char* maneuver,
                        const std::vector<Bearing>& bearings,
                        const Eigen::Matrix3d& R_body_from_camera, const MeasurementNoise& noise,
                        const JointEstimatorOptions& options) {
  JointEstimate out;
  // The joint options first: a bad setting is kInvalidInput whatever the
  // bearings, not hidden behind a failure of the paper's calibration.
  if (const std::string bad = options.Check(); !bad.empty()) {
    out.status = Status::kInvalidInput;
    out.message = "joint estimator: " + bad;
  } else if (paper.status != Status::kOk) {
    out.status = paper.status;
    out.message = std::string("joint estimator, ") + maneuver + " initialisation: " + paper.message;
  } else {
    out = EstimateJoint(bearings, R_body_from_camera, noise, paper.calibration, options);
  }
  out.paper = std::move(paper);
  return out;
}

}  // namespace

JointEstimate CalibrateJointOverflight(const std::vector<Bearing>& bearings,
                                       const Eigen::Matrix3d& R_body_from_camera,
                                       const MeasurementNoise& noise,
                                       const OverflightCalibrationOptions& paper_options,
                                       const JointEstimatorOptions& options) {
  return FromPaper(CalibrateOverflight(bearings, R_body_from_camera, noise, paper_options),
                   "overflight", bearings, R_body_from_camera, noise, options);
}

JointEstimate CalibrateJointLoiter(const std::vector<Bearing>& bearings,
                                   const Eigen::Matrix3d& R_body_from_camera,
                                   const MeasurementNoise& noise,
                                   const LoiterCalibrationOptions& paper_options,
                                   const JointEstimatorOptions& options) {
  return FromPaper(CalibrateLoiter(bearings, R_body_from_camera, noise, paper_options), "loiter",
                   bearings, R_body_from_camera, noise, options);
}

}  // namespace geoloc::estimator
