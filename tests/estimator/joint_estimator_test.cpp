#include "geoloc/estimator/joint_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/cramer_rao.h"
#include "geoloc_test/eigen_matchers.h"
#include "noisy_bearings.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;
const double kBias = 30.0 * M_PI / 180;
const double kDeg = M_PI / 180;

Eigen::Matrix3d OverflightCamera() {
  return geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
}
Eigen::Matrix3d LoiterCamera() {
  return geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
}

// Noise-free bearings weighted by the paper's noise model: the bias
// correction (a property of noisy data) is off.
JointEstimatorOptions NoiseFreeOptions() {
  JointEstimatorOptions o;
  o.second_order_bias_correction = false;
  return o;
}

TEST(JointEstimator, OverflightRecoversNoiseFreeTruth) {
  const auto bearings = test::ExactBearings(test::OverflightFrames(), OverflightCamera(),
                                            Eigen::Vector3d::Zero(), kBias);
  const JointEstimate r = CalibrateJointOverflight(bearings, OverflightCamera(), test::PaperNoise(),
                                                   {}, NoiseFreeOptions());
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -45.0, 45.0 * 1e-6);
  EXPECT_THAT(r.goi_in_nav, IsNear(Eigen::Vector3d::Zero(), 45.0 * 1e-6));
  EXPECT_NEAR(r.calibration.goi_down_m(), 0.0, 45.0 * 1e-6);
  EXPECT_EQ(r.bearings_used, static_cast<int>(bearings.size()));
  EXPECT_GT(r.yaw_bias_sigma_rad(), 0.0);
  EXPECT_LT(r.final_cost, 1e-12);
}

TEST(JointEstimator, LoiterRecoversNoiseFreeTruth) {
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), LoiterCamera(), Eigen::Vector3d::Zero(), kBias);
  const JointEstimate r =
      CalibrateJointLoiter(bearings, LoiterCamera(), test::PaperNoise(), {}, NoiseFreeOptions());
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -45.0, 45.0 * 1e-6);
  EXPECT_THAT(r.goi_in_nav, IsNear(Eigen::Vector3d::Zero(), 45.0 * 1e-6));
}

TEST(JointEstimator, ZeroNoiseModelRecoversTruthWithDefaults) {
  const auto bearings =
      test::ExactBearings(test::LoiterFrames(), LoiterCamera(), Eigen::Vector3d(5, -3, 2), kBias);
  const MeasurementNoise zero{0, 0, 0, 0, 0, 0, 0, 0};
  const JointEstimate r = CalibrateJointLoiter(bearings, LoiterCamera(), zero);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.calibration.h_m, -47.0, 47.0 * 1e-6);
  EXPECT_THAT(r.goi_in_nav, IsNear(Eigen::Vector3d(5, -3, 2), 47.0 * 1e-6));
  EXPECT_TRUE(r.covariance.allFinite());
}

TEST(JointEstimator, HeldGoiDownEstimatesTheRest) {
  const auto bearings = test::ExactBearings(test::OverflightFrames(), OverflightCamera(),
                                            Eigen::Vector3d::Zero(), kBias);
  GoiCalibration init;
  init.yaw_bias_rad = 20 * kDeg;
  init.reference_down_m = -45.0;
  init.h_m = -45.0;
  init.goi_ne_m = {3.0, -4.0};
  JointEstimatorOptions o;
  o.estimate_goi_down = false;
  o.second_order_bias_correction = false;
  const JointEstimate r = EstimateJoint(bearings, OverflightCamera(), test::PaperNoise(), init, o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_NEAR(r.calibration.yaw_bias_rad, kBias, 1e-6 * kBias);
  EXPECT_NEAR(r.goi_in_nav.z(), 0.0, 1e-12);
  EXPECT_NEAR(r.covariance(2, 2), 0.0, 1e-12);
}

TEST(JointEstimator, ReportsFailuresWithStatus) {
  const auto bearings = test::ExactBearings(test::OverflightFrames(), OverflightCamera(),
                                            Eigen::Vector3d::Zero(), kBias);
  GoiCalibration init;
  JointEstimatorOptions bad;
  bad.weight_updates = 0;
  EXPECT_EQ(EstimateJoint(bearings, OverflightCamera(), test::PaperNoise(), init, bad).status,
            Status::kInvalidInput);
  const std::vector<Bearing> one(bearings.begin(), bearings.begin() + 1);
  init.reference_down_m = -45.0;
  init.h_m = -45.0;
  const JointEstimate r = EstimateJoint(one, OverflightCamera(), test::PaperNoise(), init);
  EXPECT_EQ(r.status, Status::kTooFewBearings);
  EXPECT_TRUE(r.covariance.allFinite());
  const JointEstimate none = CalibrateJointOverflight({}, OverflightCamera(), test::PaperNoise());
  EXPECT_NE(none.status, Status::kOk);
}

// A start far enough from the truth that Levenberg-Marquardt needs several
// iterations (the HeldGoiDown case's, with the GOI down free).
GoiCalibration OffStart() {
  GoiCalibration init;
  init.yaw_bias_rad = 20 * kDeg;
  init.reference_down_m = -45.0;
  init.h_m = -42.0;
  init.goi_ne_m = {3.0, -4.0};
  return init;
}

TEST(JointEstimatorTermination, ConvergedSolveIsOkWithItsTermination) {
  const auto bearings = test::ExactBearings(test::OverflightFrames(), OverflightCamera(),
                                            Eigen::Vector3d::Zero(), kBias);
  const JointEstimate r = EstimateJoint(bearings, OverflightCamera(), test::PaperNoise(),
                                        OffStart(), NoiseFreeOptions());
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_EQ(r.solver_termination, SolverTermination::kConvergence);
  EXPECT_STREQ(SolverTerminationName(r.solver_termination), "convergence");
  EXPECT_GT(r.solver_iterations, 1);  // the start needs more than one step
  EXPECT_LE(r.solver_iterations, NoiseFreeOptions().weight_updates * 50);
  EXPECT_LT(r.final_cost, 1e-12);
  EXPECT_GT(r.initial_cost, r.final_cost);
  EXPECT_TRUE(r.message.empty()) << r.message;
}

TEST(JointEstimatorTermination, IterationCapIsNotOkButKeepsTheEstimate) {
  const auto bearings = test::ExactBearings(test::OverflightFrames(), OverflightCamera(),
                                            Eigen::Vector3d::Zero(), kBias);
  const GoiCalibration init = OffStart();
  JointEstimatorOptions o = NoiseFreeOptions();
  o.max_solver_iterations = 1;
  o.weight_updates = 1;
  const JointEstimate r = EstimateJoint(bearings, OverflightCamera(), test::PaperNoise(), init, o);
  EXPECT_EQ(r.status, Status::kIterationLimit) << r.message;
  EXPECT_STREQ(StatusName(r.status), "iteration_limit");
  EXPECT_TRUE(HasEstimate(r.status));
  EXPECT_EQ(r.solver_termination, SolverTermination::kNoConvergence);
  EXPECT_STREQ(SolverTerminationName(r.solver_termination), "no_convergence");
  EXPECT_EQ(r.solver_iterations, 1);
  EXPECT_NE(r.message.find("max_solver_iterations = 1"), std::string::npos) << r.message;
  // The estimate is there: one step from the start, downhill, finite, with
  // its covariance and h, but not yet the truth.
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_TRUE(r.goi_in_nav.allFinite());
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_GT(r.yaw_bias_sigma_rad(), 0.0);
  EXPECT_NE(r.calibration.yaw_bias_rad, init.yaw_bias_rad);
  EXPECT_GT(std::abs(r.calibration.yaw_bias_rad - kBias), 1e-9);
  EXPECT_TRUE(std::isfinite(r.calibration.h_m));
  EXPECT_EQ(r.bearings_used, static_cast<int>(bearings.size()));

  // Each of the weight_updates solves takes its one step; the last one's cap
  // decides the status.
  o.weight_updates = 2;
  const JointEstimate two =
      EstimateJoint(bearings, OverflightCamera(), test::PaperNoise(), init, o);
  EXPECT_EQ(two.status, Status::kIterationLimit) << two.message;
  EXPECT_EQ(two.solver_iterations, 2);
}

TEST(JointEstimatorTermination, NothingSolvedBeforeTheInputIsChecked) {
  JointEstimatorOptions bad;
  bad.max_solver_iterations = 0;
  const JointEstimate r =
      EstimateJoint({}, OverflightCamera(), test::PaperNoise(), OffStart(), bad);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.solver_termination, SolverTermination::kNotRun);
  EXPECT_EQ(r.solver_iterations, 0);
}

// The Calibrate* entry points check the joint options before the paper's
// calibration runs: a bad setting is kInvalidInput, in the options' words,
// whatever the bearings (here none, which the paper's method would report
// as too few).
TEST(JointEstimatorOptions, CheckedAtTheCalibrateEntryPoints) {
  JointEstimatorOptions bad;
  bad.max_solver_iterations = 0;
  for (const JointEstimate& r :
       {CalibrateJointOverflight({}, OverflightCamera(), test::PaperNoise(), {}, bad),
        CalibrateJointLoiter({}, LoiterCamera(), test::PaperNoise(), {}, bad)}) {
    EXPECT_EQ(r.status, Status::kInvalidInput);
    EXPECT_NE(r.message.find("JointEstimatorOptions.max_solver_iterations must be >= 1"),
              std::string::npos)
        << r.message;
  }
}

struct McFigures {
  double yaw_rms = 0, h_rms = 0, yaw_crlb = 0, h_crlb = 0, paper_yaw_rms = 0;
  NeesSummary nees4, nees5;
  int failures = 0;
};

// Seeded Monte Carlo of the joint estimator against the CRLB.
McFigures RunMonteCarlo(bool overflight, int runs, std::uint64_t seed) {
  const auto frames = overflight ? test::OverflightFrames() : test::LoiterFrames();
  const Eigen::Matrix3d Rbc = overflight ? OverflightCamera() : LoiterCamera();
  const MeasurementNoise noise = test::PaperNoise();
  const Eigen::Vector3d goi = Eigen::Vector3d::Zero();
  const CramerRaoBound crlb =
      ComputeGoiCramerRaoBound(test::TruePosesSeeing(frames, Rbc, goi), goi, Rbc, noise);
  EXPECT_EQ(crlb.status, Status::kOk) << crlb.message;
  McFigures f;
  f.yaw_crlb = crlb.yaw_bias_sigma_rad;
  f.h_crlb = crlb.h_sigma_m;
  std::vector<double> nees4, nees5;
  double sy = 0, sh = 0, sp = 0;
  int n = 0;
  for (int run = 0; run < runs; ++run) {
    Random rng(seed, static_cast<std::uint64_t>(run), 0);  // run `run`'s own stream
    const auto obs = test::SimulateBearings(frames, Rbc, {goi}, kBias, noise, rng);
    const JointEstimate r = overflight ? CalibrateJointOverflight(obs.bearings[0], Rbc, noise)
                                       : CalibrateJointLoiter(obs.bearings[0], Rbc, noise);
    if (r.status != Status::kOk) {
      ++f.failures;
      continue;
    }
    ++n;
    const double true_h = -45.0 - goi.z();
    Eigen::Matrix<double, 5, 1> e;
    e << r.goi_in_nav - goi, r.calibration.yaw_bias_rad - kBias, r.calibration.h_m - true_h;
    sy += e(3) * e(3);
    sh += e(4) * e(4);
    const double pe = r.paper.calibration.yaw_bias_rad - kBias;
    sp += pe * pe;
    nees4.push_back(Nees(e.head<4>(), r.covariance.topLeftCorner<4, 4>()));
    nees5.push_back(Nees(e, r.covariance));
  }
  f.yaw_rms = std::sqrt(sy / std::max(n, 1));
  f.h_rms = std::sqrt(sh / std::max(n, 1));
  f.paper_yaw_rms = std::sqrt(sp / std::max(n, 1));
  f.nees4 = SummarizeNees(nees4, 4);
  f.nees5 = SummarizeNees(nees5, 5);
  return f;
}

void Print(const char* name, const McFigures& f) {
  std::printf(
      "%s: dpsi rms %.3f deg (CRLB %.3f, ratio %.3f; paper %.2f deg), h rms %.3f m (CRLB %.3f, "
      "ratio %.3f), NEES4 %.3f [%.3f, %.3f], NEES5 %.3f [%.3f, %.3f], failures %d\n",
      name, f.yaw_rms / kDeg, f.yaw_crlb / kDeg, f.yaw_rms / f.yaw_crlb, f.paper_yaw_rms / kDeg,
      f.h_rms, f.h_crlb, f.h_rms / f.h_crlb, f.nees4.mean, f.nees4.band.lower, f.nees4.band.upper,
      f.nees5.mean, f.nees5.band.lower, f.nees5.band.upper, f.failures);
}

TEST(JointEstimatorMonteCarlo, OverflightReachesTheBoundAndIsConsistent) {
  const McFigures f = RunMonteCarlo(true, 100, 20180219);
  Print("overflight", f);
  EXPECT_EQ(f.failures, 0);
  EXPECT_LE(f.yaw_rms, 1.25 * f.yaw_crlb);
  EXPECT_LE(f.h_rms, 1.25 * f.h_crlb);
  EXPECT_LE(f.yaw_rms, 3.5 * kDeg);
  EXPECT_TRUE(f.nees4.consistent) << f.nees4.mean;
}

TEST(JointEstimatorMonteCarlo, LoiterReachesTheBoundAndIsConsistent) {
  const McFigures f = RunMonteCarlo(false, 50, 20180220);
  Print("loiter", f);
  EXPECT_EQ(f.failures, 0);
  EXPECT_LE(f.yaw_rms, 1.25 * f.yaw_crlb);
  EXPECT_LE(f.h_rms, 1.25 * f.h_crlb);
  EXPECT_TRUE(f.nees4.consistent) << f.nees4.mean;
}

// The acceptance's 500 runs per maneuver; slow under sanitizers.
TEST(JointEstimatorMonteCarlo, DISABLED_FiveHundredRunsBothManeuvers) {
  for (bool overflight : {true, false}) {
    const McFigures f = RunMonteCarlo(overflight, 500, 500 + overflight);
    Print(overflight ? "overflight-500" : "loiter-500", f);
    EXPECT_LE(f.yaw_rms, 1.25 * f.yaw_crlb);
    EXPECT_LE(f.h_rms, 1.25 * f.h_crlb);
    EXPECT_TRUE(f.nees4.consistent) << f.nees4.mean;
  }
}

}  // namespace
}  // namespace geoloc::estimator
