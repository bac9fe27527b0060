// End-to-end synthetic mode against analytic truth: noise-free recovery,
// failure counting, determinism across thread counts.
#include "geoloc/harness/evaluation/evaluation.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/report.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

std::string PaperFile(const std::string& name) {
  return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + name + ".yaml";
}

std::vector<std::string> NoiseFree() {
  return {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0",   "sensors.sigma_yaw_deg=0",
          "sensors.sigma_pitch_deg=0",    "sensors.sigma_roll_deg=0", "sensors.sigma_px=0"};
}

class NoiseFreeRecovery : public ::testing::TestWithParam<std::string> {};

TEST_P(NoiseFreeRecovery, IteratedRecoversBiasAltitudeAndTarget) {
  auto sets = NoiseFree();
  sets.push_back("estimator.linearization=iterated");
  sets.push_back("estimator.fixed_point_tolerance_deg=1e-10");
  const scenes::Scenario s = scenes::LoadScenario(PaperFile(GetParam()), sets);
  const RunResult r = RunSynthetic(s, 7, 0);
  const MethodResult& paper = *r.Find("paper");
  ASSERT_TRUE(paper.ok) << paper.reason << ": " << paper.message;
  EXPECT_GT(r.goi_bearings, 20);
  EXPECT_LT(std::abs(paper.yaw_bias_error_deg), 1e-6 * s.sensors.yaw_bias_deg);
  EXPECT_LT(std::abs(paper.h_error_m), 1e-6 * s.flight.altitude_m);
  EXPECT_LT(paper.target_error_ned_m.norm(), 1e-6 * (s.target.p_in_nav.norm() + 1.0));
  // The estimators beyond the paper recover the truth as well.
  for (const char* name : {"joint", "joint_fused"}) {
    const MethodResult& m = *r.Find(name);
    ASSERT_TRUE(m.ok) << name << ": " << m.reason << ": " << m.message;
    EXPECT_LT(std::abs(m.yaw_bias_error_deg), 1e-6 * s.sensors.yaw_bias_deg) << name;
    EXPECT_LT(std::abs(m.h_error_m), 1e-6 * s.flight.altitude_m) << name;
    EXPECT_LT(m.target_error_ned_m.norm(), 1e-6 * (s.target.p_in_nav.norm() + 1.0)) << name;
  }
}

TEST_P(NoiseFreeRecovery, PaperSingleLinearisationLeavesItsResidualBias) {
  // Expected behaviour, not error: eq (7) is linearised 30 deg from the
  // truth; noise-free it leaves the truncation bias the estimator tests pin.
  const scenes::Scenario s = scenes::LoadScenario(PaperFile(GetParam()), NoiseFree());
  const RunResult r = RunSynthetic(s, 7, 0);
  const MethodResult& paper = *r.Find("paper");
  ASSERT_TRUE(paper.ok) << paper.message;
  std::printf(
      "[ residual ] %s: paper single linearisation, noise-free: delta psi error %.4f deg, "
      "h error %.4f m\n",
      GetParam().c_str(), paper.yaw_bias_error_deg, paper.h_error_m);
  EXPECT_GT(std::abs(paper.yaw_bias_error_deg), 0.5);
  EXPECT_LT(std::abs(paper.yaw_bias_error_deg), 3.0);
  // With no noise the usual approach's error is the pure yaw-bias rotation.
  const MethodResult& usual = *r.Find("usual");
  ASSERT_TRUE(usual.ok);
  EXPECT_GT(usual.target_error_ned_m.head<2>().norm(), 10.0);
}

INSTANTIATE_TEST_SUITE_P(Paper, NoiseFreeRecovery, ::testing::Values("overflight", "loiter"));

TEST(SyntheticRun, TargetOutOfViewIsACountedFailure) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"), {"target.east_m=500"});
  MonteCarloOptions o;
  o.runs = 3;
  const MonteCarloResult r = RunMonteCarlo(s, o);
  EXPECT_EQ(r.Find("paper")->succeeded, 0);
  EXPECT_EQ(r.Find("paper")->failures.at("target_not_in_view"), 3);
  EXPECT_EQ(r.Find("usual")->failures.at("target_not_in_view"), 3);
}

TEST(SyntheticRun, GoiNeverInViewIsACountedFailure) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"), {"goi.east_m=400"});
  const RunResult r = RunSynthetic(s, 1, 0);
  EXPECT_FALSE(r.Find("paper")->ok);
  EXPECT_EQ(r.Find("paper")->reason, "goi_never_in_view");
  EXPECT_TRUE(r.Find("usual")->ok);  // the usual approach needs no GOI
}

TEST(SyntheticRun, NoStereoPairIsACountedFailure) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"), {"estimator.l1=1000"});
  const RunResult r = RunSynthetic(s, 1, 0);
  EXPECT_FALSE(r.Find("paper")->ok);
  EXPECT_EQ(r.Find("paper")->reason, "no_stereo_pair");
  EXPECT_NE(r.Find("paper")->message.find("D_pt"), std::string::npos);
}

TEST(MonteCarlo, SameFiguresForAnyThreadCount) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("loiter"));
  MonteCarloOptions o;
  o.runs = 6;
  o.seed = 42;
  o.threads = 1;
  const std::string one = ToJson(RunMonteCarlo(s, o), s).dump();
  o.threads = 2;
  const std::string two = ToJson(RunMonteCarlo(s, o), s).dump();
  o.threads = 5;
  const std::string five = ToJson(RunMonteCarlo(s, o), s).dump();
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, five);
  o.seed = 43;
  EXPECT_NE(one, ToJson(RunMonteCarlo(s, o), s).dump());
}

TEST(MonteCarlo, JsonCarriesThePaperTables) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"));
  MonteCarloOptions o;
  o.runs = 4;
  const nlohmann::json j = ToJson(RunMonteCarlo(s, o), s);
  for (const char* k : {"north_m", "east_m"}) {
    for (const char* stat : {"rms", "std", "max"}) {
      EXPECT_TRUE(j["usual"][k].contains(stat)) << k << "." << stat;
    }
  }
  for (const char* k : {"north_m", "east_m", "up_m", "h_m", "yaw_bias_deg"}) {
    EXPECT_EQ(j["paper"][k]["count"], 4) << k;
  }
  EXPECT_EQ(j["paper"]["failed"]["count"], 0);
  EXPECT_EQ(j["joint"]["nees"]["dof"], 4);
  EXPECT_EQ(j["joint_fused"]["nees"]["dof"], 3);
  EXPECT_GT(j["crlb"]["yaw_bias_sigma_deg"].get<double>(), 0.0);
  EXPECT_GT(j["crlb"]["h_sigma_m"].get<double>(), 0.0);
  for (const char* method : {"usual", "terrain", "paper", "joint", "joint_fused"}) {
    EXPECT_TRUE(j.contains(method)) << method;
  }
  EXPECT_EQ(j["runs"], 4);
}

TEST(MonteCarlo, ConvergedJointSolvesAreNotCapped) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"));
  MonteCarloOptions o;
  o.runs = 3;
  const MonteCarloResult r = RunMonteCarlo(s, o);
  const nlohmann::json j = ToJson(r, s);
  for (const char* method : {"usual", "terrain", "paper", "joint", "joint_fused"}) {
    EXPECT_EQ(r.Find(method)->capped, 0) << method;
    EXPECT_EQ(j[method]["capped"], 0) << method;
  }
  std::ostringstream text;
  PrintMonteCarloTables(text, r);
  EXPECT_EQ(text.str().find("iteration cap"), std::string::npos) << text.str();
}

// The joint solver capped at one iteration, which the paper's start (about
// a degree off, Table IV) never meets: every joint estimate is capped, still
// scored (succeeded, in the tables), and counted in the JSON and the text.
TEST(MonteCarlo, CountsCappedSolvesPerMethod) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"));
  MonteCarloOptions o;
  o.runs = 3;
  o.joint_methods.joint.max_solver_iterations = 1;
  const MonteCarloResult r = RunMonteCarlo(s, o);
  for (const char* method : {"joint", "joint_fused"}) {
    const MethodStats& m = *r.Find(method);
    EXPECT_EQ(m.succeeded, 3) << method;
    EXPECT_EQ(m.capped, 3) << method;
    EXPECT_EQ(m.north_m.count, 3) << method;
    EXPECT_TRUE(m.failures.empty()) << method;
  }
  for (const char* method : {"usual", "terrain", "paper"}) EXPECT_EQ(r.Find(method)->capped, 0);
  const nlohmann::json j = ToJson(r, s);
  EXPECT_EQ(j["joint"]["capped"], 3);
  EXPECT_EQ(j["joint_fused"]["capped"], 3);
  EXPECT_EQ(j["paper"]["capped"], 0);
  std::ostringstream text;
  PrintMonteCarloTables(text, r);
  EXPECT_NE(text.str().find("joint ML calibration, single shot: 3 of 3 runs stopped at the "
                            "solver's iteration cap"),
            std::string::npos)
      << text.str();
  // Each run's result says so too, with the solver's message.
  const MethodResult& joint = *r.runs.at(0).Find("joint");
  EXPECT_TRUE(joint.ok);
  EXPECT_TRUE(joint.capped);
  EXPECT_NE(joint.message.find("max_solver_iterations = 1"), std::string::npos) << joint.message;

  // Only the fusion capped: joint_fused alone counts it.
  o.joint_methods = {};
  o.joint_methods.fusion.max_solver_iterations = 1;
  o.joint_methods.fusion.weight_updates = 1;
  o.runs = 2;
  const MonteCarloResult f = RunMonteCarlo(s, o);
  EXPECT_EQ(f.Find("joint")->capped, 0);
  EXPECT_EQ(f.Find("joint_fused")->capped, 2);
  EXPECT_EQ(f.Find("joint_fused")->succeeded, 2);
}

TEST(JointMethodOptions, CheckedAtEveryEntryPoint) {
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("overflight"));
  JointMethodOptions bad;
  bad.joint.max_solver_iterations = 0;
  const auto expect_message = [](const auto& call, const std::string& words) {
    try {
      call();
      ADD_FAILURE() << "expected InputError naming " << words;
    } catch (const scenes::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const std::string joint_words = "JointEstimatorOptions.max_solver_iterations must be >= 1";
  expect_message([&] { RunSynthetic(s, 1, 0, bad); }, joint_words);
  expect_message([&] { EstimateAndScore(s, Observations{}, 0, bad); }, joint_words);
  JointMethodOptions bad_fusion;
  bad_fusion.fusion.weight_updates = 0;
  expect_message([&] { RunSynthetic(s, 1, 0, bad_fusion); },
                 "TargetFusionOptions.weight_updates must be >= 1");

  // Monte Carlo checks them (and its own fields, by name, not by CLI flag)
  // before any run starts.
  MonteCarloOptions o;
  o.runs = 3;
  o.joint_methods = bad;
  int runs_started = 0;
  o.on_run = [&runs_started](int) { ++runs_started; };
  expect_message([&] { RunMonteCarlo(s, o); }, joint_words);
  EXPECT_EQ(runs_started, 0);
  o.joint_methods = {};
  o.runs = 0;
  expect_message([&] { RunMonteCarlo(s, o); }, "MonteCarloOptions.runs must be in [1, ");
  o.runs = 1;
  o.threads = -1;
  expect_message([&] { RunMonteCarlo(s, o); }, "MonteCarloOptions.threads must be in [0, 1024]");
  o.threads = 0;
  o.mode = SourceMode::kRecorded;  // a mode a Monte Carlo has no source for
  expect_message([&] { RunMonteCarlo(s, o); }, "MonteCarloOptions.mode must be synthetic");
  for (const std::string& m : {o.Check(), bad.Check()}) {
    EXPECT_EQ(m.find("--"), std::string::npos) << m;  // no CLI flag names
  }
}

TEST(MonteCarlo, LoiterFixedPointHasTheShapeOfTableIII) {
  // At the paper's settings the iterate is within 0.05 deg of its limit after
  // at most 6 steps of eq (16), in every run.
  const scenes::Scenario s = scenes::LoadScenario(PaperFile("loiter"));
  for (std::uint64_t run = 0; run < 5; ++run) {
    const RunResult r = RunSynthetic(s, 3, run);
    ASSERT_TRUE(r.Find("paper")->ok) << r.Find("paper")->message;
    const auto& trace = r.calibration.yaw_bias_trace_rad;
    const double limit = trace.back();
    const double at6 = trace[std::min<size_t>(6, trace.size() - 1)];
    EXPECT_LT(std::abs(at6 - limit) * 180 / M_PI, 0.05) << "run " << run;
    EXPECT_LE(r.calibration.iterations, 10) << "run " << run;
  }
}

}  // namespace
}  // namespace geoloc::harness
