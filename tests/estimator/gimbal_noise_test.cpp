// A gimbal's report noise in the estimators' noise models
// (MeasurementNoise::sigma_pan_rad, sigma_tilt_rad): the mount's
// derivatives in pan and tilt against finite differences of the mount
// built from its angles, eq (8)'s equation-error covariance and the
// residual covariance of the joint ML against the sampled ones, the CRLB's
// Schur form against the marginal information with numeric Jacobians, and
// a Monte Carlo of the joint estimator against the bound and its own
// covariance (NEES), on a pass beside the GOI with the gimbal pointing at it.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/cramer_rao.h"
#include "geoloc/estimator/geolocation_equation.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/yaw_bias_wls.h"
#include "geoloc/random/random.h"
#include "geoloc_test/eigen_matchers.h"
#include "geoloc_test/numeric_jacobian.h"
#include "noisy_bearings.h"
#include "ray_model.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;
constexpr double kDeg = M_PI / 180.0;
constexpr double kBias = 30.0 * kDeg;

// The gimbal mount from its angles as docs/conventions.md defines it,
// independently of bearing.h: Rz(pan) * forward(tilt).
Eigen::Matrix3d Gimbal(double pan_rad, double tilt_rad) {
  Eigen::Matrix3d Rz;
  Rz << std::cos(pan_rad), -std::sin(pan_rad), 0, std::sin(pan_rad), std::cos(pan_rad), 0, 0, 0, 1;
  return Rz * geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, tilt_rad);
}

// Pan and tilt that put the optical axis along d_in_body (scenes' point_at).
Eigen::Vector2d AnglesAlong(const Eigen::Vector3d& d) {
  return {std::atan2(d.y(), d.x()), std::atan2(d.z(), d.head<2>().norm())};
}

TEST(GimbalMount, ThePerturbationIsTheMountAtTheMovedAngles) {
  for (const auto& [pan, tilt] : {std::pair{0.4, 0.8}, {-2.9, 0.1}, {1.7, 1.5}, {3.0, -0.3}}) {
    const Eigen::Matrix3d R = Gimbal(pan, tilt);
    for (const auto& [a, b] : {std::pair{0.3, -0.2}, {-1.1, 0.7}, {1e-3, 2e-3}}) {
      EXPECT_THAT(PerturbGimbalMount(R, a, b), IsNear(Gimbal(pan + a, tilt + b), 1e-14))
          << pan << " " << tilt << " " << a << " " << b;
    }
    // The derivatives against central differences of the mount's angles.
    const double h = 1e-6;
    const GimbalMountDerivatives d = GimbalMountDerivativesOf(R);
    const Eigen::Matrix3d d_pan = (Gimbal(pan + h, tilt) - Gimbal(pan - h, tilt)) / (2 * h);
    const Eigen::Matrix3d d_tilt = (Gimbal(pan, tilt + h) - Gimbal(pan, tilt - h)) / (2 * h);
    EXPECT_THAT(d.d_pan, IsNear(d_pan, 1e-9));
    EXPECT_THAT(d.d_tilt, IsNear(d_tilt, 1e-9));
  }
}

// A bearing of `point` seen through the gimbal at (pan, tilt) from a
// tilted pose, with its mount carried.
Bearing GimbalBearing(double pan, double tilt, const Eigen::Vector3d& point) {
  const test::TruthFrame f{0.0, {-30.0, -40.0, -45.0}, {0.3, 0.05, -0.04}};
  Bearing b;
  b.nav.p_in_nav = f.p_in_nav;
  b.nav.attitude = f.attitude;
  b.R_body_from_camera = Gimbal(pan, tilt);
  EXPECT_TRUE(test::Observe(f, *b.R_body_from_camera, point, M_PI / 2 - 0.01, &b.xy_image));
  return b;
}

TEST(GimbalMount, EquationJacobianGMatchesFiniteDifferencesOfTheAngles) {
  const double pan = 1.1, tilt = 0.6;
  const Eigen::Vector3d goi(5.0, 3.0, 1.0);
  const Bearing b = GimbalBearing(pan, tilt, goi);
  const GeolocationLinearization lin = LinearizeGeolocation(b, Eigen::Matrix3d::Zero(), 1.0, 0.0);
  ASSERT_EQ(lin.status, Status::kOk) << lin.message;
  const auto G = test::NumericJacobian<2, 2>(
      [&](const Eigen::Vector2d& a) -> Eigen::Vector2d {
        Bearing moved = b;
        moved.R_body_from_camera = Gimbal(a(0), a(1));
        return LinearizeGeolocation(moved, Eigen::Matrix3d::Zero(), 1.0, 0.0).F;
      },
      Eigen::Vector2d(pan, tilt));
  EXPECT_THAT(lin.G, IsNear(G, 1e-5));
  EXPECT_GT(lin.G.norm(), 10.0);  // metres per radian at ~70 m: not a vacuous match
  // The fixed mount has no angles.
  Bearing fixed = b;
  fixed.R_body_from_camera.reset();
  EXPECT_EQ(LinearizeGeolocation(fixed, Gimbal(pan, tilt), 1.0, 0.0).G, Eigen::Matrix2d::Zero());
}

TEST(GimbalMount, ProjectionJacobianMatchesFiniteDifferencesOfTheAngles) {
  const Eigen::Vector3d X(5.0, 3.0, 1.0);
  internal::Pose6 pose;
  pose << -30.0, -40.0, -45.0, 0.3, 0.05, -0.04;
  const test::TruthFrame f{0.0, pose.head<3>(), {pose(3), pose(4), pose(5)}};
  const Eigen::Vector2d a0 =
      AnglesAlong(geometry::RotationNavFromBody(f.attitude).transpose() * (X - f.p_in_nav)) +
      Eigen::Vector2d(0.1, -0.05);  // a little off centre
  const Eigen::Matrix2d J = internal::MountJacobian(X, pose, Gimbal(a0(0), a0(1)).transpose());
  const auto numeric = test::NumericJacobian<2, 2>(
      [&](const Eigen::Vector2d& a) -> Eigen::Vector2d {
        Eigen::Vector2d xy;
        EXPECT_TRUE(test::Observe(f, Gimbal(a(0), a(1)), X, M_PI / 2 - 0.01, &xy));
        return xy;
      },
      a0);
  EXPECT_THAT(J, IsNear(numeric, 1e-7));
  EXPECT_GT(J.norm(), 0.5);
}

// Eq (8)'s equation error W_k: the covariance the WLS weighs bearing k
// with, A Q1 A^T + B Q2 B^T + G Qg G^T, against the sample covariance of F
// when y_1, the yaw and the reported angles are drawn with that noise.
TEST(GimbalNoise, EquationErrorCovarianceMatchesTheSampledOne) {
  const double pan = 1.1, tilt = 0.6;
  const Eigen::Vector3d goi(5.0, 3.0, 1.0);
  const Bearing b = GimbalBearing(pan, tilt, goi);
  MeasurementNoise noise = test::PaperNoise();
  noise.sigma_pitch_rad = noise.sigma_roll_rad = noise.sigma_yaw_rad = 0.5 * kDeg;
  noise.sigma_pan_rad = 1.0 * kDeg;
  noise.sigma_tilt_rad = 0.7 * kDeg;
  const GeolocationLinearization lin = LinearizeGeolocation(b, Eigen::Matrix3d::Zero(), 1.0, 0.0);
  ASSERT_EQ(lin.status, Status::kOk);
  const Eigen::Matrix2d predicted = lin.A * noise.Q1() * lin.A.transpose() +
                                    noise.Q2() * lin.B * lin.B.transpose() +
                                    lin.G * noise.QGimbal() * lin.G.transpose();
  const Eigen::Matrix2d gimbal_part = lin.G * noise.QGimbal() * lin.G.transpose();
  const int n = 40000;
  Random rng(11, 0, 0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_sq = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    Bearing m = b;
    m.nav.p_in_nav +=
        Eigen::Vector3d(noise.sigma_north_m * rng.Gaussian(), noise.sigma_east_m * rng.Gaussian(),
                        noise.sigma_down_m * rng.Gaussian());
    m.xy_image +=
        Eigen::Vector2d(noise.sigma_image_x * rng.Gaussian(), noise.sigma_image_y * rng.Gaussian());
    m.nav.attitude.pitch_rad += noise.sigma_pitch_rad * rng.Gaussian();
    m.nav.attitude.roll_rad += noise.sigma_roll_rad * rng.Gaussian();
    m.nav.attitude.yaw_rad += noise.sigma_yaw_rad * rng.Gaussian();
    m.R_body_from_camera = Gimbal(pan + noise.sigma_pan_rad * rng.Gaussian(),
                                  tilt + noise.sigma_tilt_rad * rng.Gaussian());
    const Eigen::Vector2d F = LinearizeGeolocation(m, Eigen::Matrix3d::Zero(), 1.0, 0.0).F;
    sum += F;
    sum_sq += F * F.transpose();
  }
  const Eigen::Vector2d mean = sum / n;
  const Eigen::Matrix2d sampled = sum_sq / n - mean * mean.transpose();
  std::printf(
      "[ gimbal ] eq (8) W_k: predicted sd %.4f, %.4f m (gimbal alone %.4f, %.4f), sampled %.4f, "
      "%.4f m over %d draws\n",
      std::sqrt(predicted(0, 0)), std::sqrt(predicted(1, 1)), std::sqrt(gimbal_part(0, 0)),
      std::sqrt(gimbal_part(1, 1)), std::sqrt(sampled(0, 0)), std::sqrt(sampled(1, 1)), n);
  // A sample variance's relative standard error is sqrt(2 / n) = 0.7 %;
  // 4 of them, plus ~1 % for the curvature of eq (1) at these sigmas.
  const double tolerance = 4.0 * std::sqrt(2.0 / n) + 0.01;
  const Eigen::Matrix2d without_gimbal = predicted - gimbal_part;
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(sampled(i, i) / predicted(i, i), 1.0, tolerance) << i;
    // Without G Q_g G^T the same draws are far outside it: the match is
    // not for want of sensitivity.
    EXPECT_GT(sampled(i, i) / without_gimbal(i, i) - 1.0, 5.0 * tolerance) << i;
  }
  const double rho_predicted = predicted(0, 1) / std::sqrt(predicted(0, 0) * predicted(1, 1));
  const double rho_sampled = sampled(0, 1) / std::sqrt(sampled(0, 0) * sampled(1, 1));
  EXPECT_NEAR(rho_sampled, rho_predicted, 4.0 / std::sqrt(n) + 0.01);
}

// The pass of scenes/tags/gimbal_tags.yaml: a straight line 40 m west of
// the GOI, 45 m up at 6 m/s, 4 Hz, the gimbal pointing at the GOI.
std::vector<test::TruthFrame> PassFrames() {
  std::vector<test::TruthFrame> frames;
  for (int k = 0; k / 4.0 * 6.0 <= 160.0; ++k) {
    const double t = k / 4.0;
    // A gentle weave in the attitude, so that the mount is not the same
    // rotation of the body in every frame.
    frames.push_back(
        {t,
         {-80.0 + 6.0 * t, -40.0, -45.0},
         {0.05 * std::sin(0.3 * t), 0.03 * std::cos(0.5 * t), 0.04 * std::sin(0.7 * t)}});
  }
  return frames;
}

// The TRUE gimbal angles of a frame: the optical axis through the GOI.
Eigen::Vector2d PointAt(const test::TruthFrame& f, const Eigen::Vector3d& goi) {
  return AnglesAlong(geometry::RotationNavFromBody(f.attitude).transpose() * (goi - f.p_in_nav));
}

struct GimbalRun {
  std::vector<Bearing> bearings;
};

// One run: the image through the TRUE mount, the bearing's mount from the
// REPORTED angles (true + N(0, sigma^2)), the navigation as noisy_bearings.h.
GimbalRun SimulateGimbalPass(const std::vector<test::TruthFrame>& frames,
                             const Eigen::Vector3d& goi, const MeasurementNoise& noise,
                             Random& rng) {
  GimbalRun run;
  for (const test::TruthFrame& f : frames) {
    const Eigen::Vector2d a = PointAt(f, goi);
    Eigen::Vector2d xy;
    if (!test::Observe(f, Gimbal(a(0), a(1)), goi, 20.0 * kDeg, &xy)) continue;
    Bearing b;
    b.nav.time_s = f.time_s;
    b.nav.p_in_nav = f.p_in_nav + Eigen::Vector3d(noise.sigma_north_m * rng.Gaussian(),
                                                  noise.sigma_east_m * rng.Gaussian(),
                                                  noise.sigma_down_m * rng.Gaussian());
    b.nav.attitude.yaw_rad =
        geometry::WrapAngle(f.attitude.yaw_rad + kBias + noise.sigma_yaw_rad * rng.Gaussian());
    b.nav.attitude.pitch_rad = f.attitude.pitch_rad + noise.sigma_pitch_rad * rng.Gaussian();
    b.nav.attitude.roll_rad = f.attitude.roll_rad + noise.sigma_roll_rad * rng.Gaussian();
    b.xy_image = xy + Eigen::Vector2d(noise.sigma_image_x * rng.Gaussian(),
                                      noise.sigma_image_y * rng.Gaussian());
    b.R_body_from_camera = Gimbal(a(0) + noise.sigma_pan_rad * rng.Gaussian(),
                                  a(1) + noise.sigma_tilt_rad * rng.Gaussian());
    run.bearings.push_back(b);
  }
  return run;
}

// A good AHRS (0.5 deg) and 1 deg of gimbal report noise: the case where
// leaving the gimbal out of the model costs most.
MeasurementNoise GoodAhrsNoisyGimbal() {
  MeasurementNoise n = test::PaperNoise();
  n.sigma_pitch_rad = n.sigma_roll_rad = n.sigma_yaw_rad = 0.5 * kDeg;
  n.sigma_pan_rad = n.sigma_tilt_rad = 1.0 * kDeg;
  return n;
}

std::vector<CrlbFrame> TruthCrlbFrames(const std::vector<test::TruthFrame>& frames,
                                       const Eigen::Vector3d& goi) {
  std::vector<CrlbFrame> out;
  for (const test::TruthFrame& f : frames) {
    const Eigen::Vector2d a = PointAt(f, goi);
    CrlbFrame c;
    c.true_nav.time_s = f.time_s;
    c.true_nav.p_in_nav = f.p_in_nav;
    c.true_nav.attitude = f.attitude;
    c.points_seen = {0};
    c.R_body_from_camera = Gimbal(a(0), a(1));
    out.push_back(c);
  }
  return out;
}

// The marginal Fisher information sum_k H_k^T S_k^-1 H_k with numeric
// Jacobians of the pose and of the gimbal angles (through Gimbal(), not
// the estimator's derivatives): the Schur form of the bound with the
// angles eliminated must equal it (cramer_rao_test.cpp for the pose alone).
TEST(GimbalNoise, CramerRaoSchurFormEqualsTheMarginalInformation) {
  const Eigen::Vector3d goi(1.0, -2.0, 0.5);
  const std::vector<test::TruthFrame> frames = PassFrames();
  const MeasurementNoise noise = GoodAhrsNoisyGimbal();
  const CramerRaoBound b =
      ComputeGoiCramerRaoBound(TruthCrlbFrames(frames, goi), goi, Eigen::Matrix3d::Zero(), noise);
  ASSERT_EQ(b.status, Status::kOk) << b.message;
  Eigen::Matrix<double, 6, 1> var;
  var << std::pow(noise.sigma_north_m, 2), std::pow(noise.sigma_east_m, 2),
      std::pow(noise.sigma_down_m, 2), std::pow(noise.sigma_yaw_rad, 2),
      std::pow(noise.sigma_pitch_rad, 2), std::pow(noise.sigma_roll_rad, 2);
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  for (const test::TruthFrame& f : frames) {
    const Eigen::Vector2d a = PointAt(f, goi);
    Eigen::Matrix<double, 6, 1> eta;
    eta << f.p_in_nav, f.attitude.yaw_rad, f.attitude.pitch_rad, f.attitude.roll_rad;
    auto project = [](const Eigen::Vector3d& X, const Eigen::Matrix<double, 6, 1>& e,
                      const Eigen::Vector2d& angles) {
      const test::TruthFrame g{0.0, e.head<3>(), {e(3), e(4), e(5)}};
      Eigen::Vector2d xy;
      test::Observe(g, Gimbal(angles(0), angles(1)), X, M_PI / 2 - 1e-3, &xy);
      return xy;
    };
    const std::function<Eigen::Vector2d(const Eigen::Vector4d&)> of_theta =
        [&](const Eigen::Vector4d& t) {
          Eigen::Matrix<double, 6, 1> e = eta;
          e(3) -= t(3);
          return project(t.head<3>(), e, a);
        };
    const std::function<Eigen::Vector2d(const Eigen::Matrix<double, 6, 1>&)> of_pose =
        [&](const Eigen::Matrix<double, 6, 1>& e) { return project(goi, e, a); };
    const std::function<Eigen::Vector2d(const Eigen::Vector2d&)> of_angles =
        [&](const Eigen::Vector2d& x) { return project(goi, eta, x); };
    Eigen::Vector4d t0;
    t0 << goi, 0.0;
    const Eigen::Matrix<double, 2, 4> H = test::NumericJacobian<2, 4>(of_theta, t0);
    const Eigen::Matrix<double, 2, 6> Jp = test::NumericJacobian<2, 6>(of_pose, eta);
    const Eigen::Matrix2d Ja = test::NumericJacobian<2, 2>(of_angles, a);
    Eigen::Matrix2d S =
        Jp * var.asDiagonal() * Jp.transpose() + Ja * noise.QGimbal() * Ja.transpose();
    S.diagonal() +=
        Eigen::Vector2d(std::pow(noise.sigma_image_x, 2), std::pow(noise.sigma_image_y, 2));
    J += H.transpose() * S.inverse() * H;
  }
  const Eigen::Vector4d scale = J.diagonal().cwiseSqrt();
  const Eigen::Matrix4d rel = (b.information - J).cwiseQuotient(scale * scale.transpose());
  EXPECT_THAT(rel, IsNear(Eigen::Matrix4d::Zero(), 1e-6));
  // The gimbal noise is a real part of the bound here.
  MeasurementNoise exact = noise;
  exact.sigma_pan_rad = exact.sigma_tilt_rad = 0.0;
  const CramerRaoBound without =
      ComputeGoiCramerRaoBound(TruthCrlbFrames(frames, goi), goi, Eigen::Matrix3d::Zero(), exact);
  ASSERT_EQ(without.status, Status::kOk) << without.message;
  std::printf(
      "[ gimbal ] CRLB with 1 deg gimbal noise: dpsi %.3f deg, h %.3f m; without: %.3f deg, "
      "%.3f m\n",
      b.yaw_bias_sigma_rad / kDeg, b.h_sigma_m, without.yaw_bias_sigma_rad / kDeg,
      without.h_sigma_m);
  EXPECT_GT(b.yaw_bias_sigma_rad, 1.2 * without.yaw_bias_sigma_rad);
}

// A model with gimbal noise changes nothing for bearings without their own
// mount (a fixed mount): the same bits in every estimator.
TEST(GimbalNoise, FixedMountBearingsIgnoreIt) {
  const Eigen::Matrix3d R =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
  const Eigen::Vector3d goi(5, -3, 2);
  const MeasurementNoise plain = test::PaperNoise();
  MeasurementNoise gimbal = plain;
  gimbal.sigma_pan_rad = gimbal.sigma_tilt_rad = 2.0 * kDeg;
  Random rng(3, 0, 0);
  const std::vector<test::TruthFrame> frames = test::LoiterFrames();
  std::vector<Bearing> bearings;
  for (const Bearing& b : test::ExactBearings(frames, R, goi, kBias)) {
    Bearing m = b;
    m.xy_image += Eigen::Vector2d(1e-3 * rng.Gaussian(), 1e-3 * rng.Gaussian());
    m.nav.attitude.pitch_rad += 0.05 * rng.Gaussian();
    bearings.push_back(m);
  }
  const JointEstimate a = CalibrateJointLoiter(bearings, R, plain);
  const JointEstimate b = CalibrateJointLoiter(bearings, R, gimbal);
  ASSERT_EQ(a.status, Status::kOk) << a.message;
  EXPECT_EQ(a.goi_in_nav, b.goi_in_nav);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.paper.wls.covariance, b.paper.wls.covariance);
  std::vector<CrlbFrame> crlb_frames;
  for (const NavMeasurement& nav : test::TruePosesSeeing(frames, R, goi)) {
    crlb_frames.push_back({nav, {0}, std::nullopt});
  }
  const CramerRaoBound ca = ComputeGoiCramerRaoBound(crlb_frames, goi, R, plain);
  const CramerRaoBound cb = ComputeGoiCramerRaoBound(crlb_frames, goi, R, gimbal);
  ASSERT_EQ(ca.status, Status::kOk) << ca.message;
  EXPECT_EQ(ca.covariance, cb.covariance);
  EXPECT_EQ(ca.goi_yaw_h_covariance, cb.goi_yaw_h_covariance);
}

struct GimbalMcFigures {
  int runs = 0, failures = 0;
  Eigen::Matrix<double, 5, 1> rms = Eigen::Matrix<double, 5, 1>::Zero();  // g n, e, d, dpsi, h
  Eigen::Matrix<double, 5, 1> crlb = Eigen::Matrix<double, 5, 1>::Zero();
  NeesSummary nees4;
};

// Seeded Monte Carlo of the joint estimator on the pass, with the noise
// `model` it is told and the `truth` that is drawn.
GimbalMcFigures RunGimbalMonteCarlo(int runs, std::uint64_t seed, const MeasurementNoise& truth,
                                    const MeasurementNoise& model) {
  const std::vector<test::TruthFrame> frames = PassFrames();
  const Eigen::Vector3d goi = Eigen::Vector3d::Zero();
  const CramerRaoBound bound =
      ComputeGoiCramerRaoBound(TruthCrlbFrames(frames, goi), goi, Eigen::Matrix3d::Zero(), truth);
  EXPECT_EQ(bound.status, Status::kOk) << bound.message;
  GimbalMcFigures f;
  f.crlb = bound.goi_yaw_h_covariance.diagonal().cwiseSqrt();
  std::vector<double> nees;
  Eigen::Matrix<double, 5, 1> sum_sq = Eigen::Matrix<double, 5, 1>::Zero();
  for (int run = 0; run < runs; ++run) {
    Random rng(seed, static_cast<std::uint64_t>(run), 0);
    const GimbalRun r = SimulateGimbalPass(frames, goi, truth, rng);
    const JointEstimate j = CalibrateJointLoiter(r.bearings, Eigen::Matrix3d::Zero(), model);
    if (j.status != Status::kOk) {
      ++f.failures;
      continue;
    }
    ++f.runs;
    // h against the mean TRUE altitude of the frames (45 m above the GOI).
    Eigen::Matrix<double, 5, 1> e;
    e << j.goi_in_nav - goi, j.calibration.yaw_bias_rad - kBias, j.calibration.h_m - (-45.0);
    sum_sq += e.cwiseProduct(e);
    nees.push_back(Nees(e.head<4>(), j.covariance.topLeftCorner<4, 4>()));
  }
  f.rms = (sum_sq / std::max(f.runs, 1)).cwiseSqrt();
  f.nees4 = SummarizeNees(nees, 4);
  return f;
}

void Print(const char* name, const GimbalMcFigures& f) {
  std::printf(
      "[ gimbal ] %s, %d runs (%d failed): rms / CRLB north %.3f / %.3f m, east %.3f / %.3f m, "
      "down %.3f / %.3f m, dpsi %.3f / %.3f deg, h %.3f / %.3f m; NEES (4 dof) %.2f, 95%% band "
      "[%.2f, %.2f]\n",
      name, f.runs, f.failures, f.rms(0), f.crlb(0), f.rms(1), f.crlb(1), f.rms(2), f.crlb(2),
      f.rms(3) / kDeg, f.crlb(3) / kDeg, f.rms(4), f.crlb(4), f.nees4.mean, f.nees4.band.lower,
      f.nees4.band.upper);
}

// The joint ML told the gimbal's noise: its covariance is consistent (NEES
// in the chi-square band of the runs) and its spread is the bound's, the
// CRLB with the gimbal noise, within Monte Carlo error; told nothing of it,
// the same data give a NEES far above the band.
TEST(GimbalNoiseMonteCarlo, TheJointEstimatorModelledIsConsistentAndReachesTheBound) {
  const int runs = 300;
  const MeasurementNoise truth = GoodAhrsNoisyGimbal();
  const GimbalMcFigures f = RunGimbalMonteCarlo(runs, 20260101, truth, truth);
  Print("modelled", f);
  MeasurementNoise unaware = truth;
  unaware.sigma_pan_rad = unaware.sigma_tilt_rad = 0.0;
  const GimbalMcFigures u = RunGimbalMonteCarlo(runs, 20260101, truth, unaware);
  Print("not modelled", u);
  EXPECT_EQ(f.failures, 0);
  EXPECT_TRUE(f.nees4.consistent) << f.nees4.mean;
  EXPECT_GT(u.nees4.mean, 1.5 * u.nees4.band.upper);
  // rms / CRLB: a sample rms over n runs has a relative standard error of
  // about 1 / sqrt(2 n) = 4 % (300 runs); 3 of them either way, for an
  // efficient estimator.
  const double tolerance = 3.0 / std::sqrt(2.0 * f.runs);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(f.rms(i) / f.crlb(i), 1.0, tolerance) << i;
  }
}

// Eq (9)'s covariance with every bearing's G_k Q_g G_k^T in its weight,
// given the GOI's true down (the WLS alone): consistent over the runs when
// the model has the gimbal noise, overconfident when it does not.
TEST(GimbalNoiseMonteCarlo, TheWlsCovarianceWithTheGimbalTermsIsConsistent) {
  const int runs = 300;
  const MeasurementNoise truth = GoodAhrsNoisyGimbal();
  MeasurementNoise unaware = truth;
  unaware.sigma_pan_rad = unaware.sigma_tilt_rad = 0.0;
  YawBiasWlsOptions o;
  o.linearization = WlsLinearization::kIterated;
  const std::vector<test::TruthFrame> frames = PassFrames();
  std::vector<double> modelled, not_modelled;
  for (int run = 0; run < runs; ++run) {
    Random rng(20260102, static_cast<std::uint64_t>(run), 0);
    const GimbalRun r = SimulateGimbalPass(frames, Eigen::Vector3d::Zero(), truth, rng);
    for (const auto& [model, nees] :
         {std::pair<const MeasurementNoise*, std::vector<double>*>{&truth, &modelled},
          {&unaware, &not_modelled}}) {
      const YawBiasWlsResult w =
          EstimateYawBiasWls(r.bearings, Eigen::Matrix3d::Zero(), *model, 0.0, o);
      ASSERT_EQ(w.status, Status::kOk) << w.message;
      Eigen::Vector3d e;
      e << w.goi_ne_m, w.yaw_bias_rad - kBias;
      nees->push_back(Nees(e, w.covariance));
    }
  }
  const NeesSummary a = SummarizeNees(modelled, 3), b = SummarizeNees(not_modelled, 3);
  std::printf(
      "[ gimbal ] eq (9) NEES (3 dof) over %d runs: %.2f modelled, %.2f not; 95%% band "
      "[%.2f, %.2f]\n",
      runs, a.mean, b.mean, a.band.lower, a.band.upper);
  EXPECT_TRUE(a.consistent) << a.mean;
  EXPECT_GT(b.mean, 1.5 * b.band.upper);
}

}  // namespace
}  // namespace geoloc::estimator
