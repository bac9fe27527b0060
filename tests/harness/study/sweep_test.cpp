// The study machinery of `geoloc sweep` and `geoloc budget` (harness/sweep.h,
// budget.h) against independent truth: the Cramer-Rao bound, the noise-free
// recovery of the estimator's own tests, the additivity of variances in the
// linear regime, and a resumed study's bytes against an uninterrupted one's.
#include "geoloc/harness/study/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/study/budget.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

using ::testing::HasSubstr;

std::string Paper(const std::string& name) {
  return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + name + ".yaml";
}

// The flight-test noise of the issue: sigma_xy 0.2 m, sigma_z 1 m, attitude 1 deg.
std::vector<std::string> FlightTestNoise() {
  return {"sensors.sigma_horizontal_m=0.2", "sensors.sigma_baro_m=1", "sensors.sigma_yaw_deg=1",
          "sensors.sigma_pitch_deg=1", "sensors.sigma_roll_deg=1"};
}

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_sweep_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

const nlohmann::json& Figure(const StudyResult& r, size_t point, const std::string& method,
                             const std::string& quantity) {
  return r.results.at(point).record["figures"][method]["quantities"][quantity];
}

StudyResult Sweep(const std::string& scenario, const std::vector<std::string>& sets,
                  const std::vector<std::string>& vary, int runs, int threads = 0) {
  std::vector<SweepAxis> axes;
  for (const std::string& v : vary) axes.push_back(ParseVary(v));
  StudyOptions o;
  o.runs = runs;
  o.threads = threads;
  return RunStudy(scenario, sets, axes, GridPoints(axes, SourceMode::kSynthetic), o);
}

TEST(ParseVary, ListsRangesAndLinkedKeys) {
  SweepAxis a = ParseVary("sensors.sigma_px=0.5, 1,2");
  EXPECT_EQ(a.keys, std::vector<std::string>{"sensors.sigma_px"});
  EXPECT_EQ(a.values, (std::vector<std::string>{"0.5", "1", "2"}));
  // A range includes STOP when it is a whole number of steps away, and its
  // values print without float dust.
  a = ParseVary("sensors.sigma_px=0:1:0.1");
  ASSERT_EQ(a.values.size(), 11u);
  EXPECT_EQ(a.values[3], "0.3");
  EXPECT_EQ(a.values[10], "1");
  EXPECT_EQ(ParseVary("x=-0.3:0.3:0.1").values[3], "0");
  EXPECT_EQ(ParseVary("x=10:0:-5").values, (std::vector<std::string>{"10", "5", "0"}));
  EXPECT_EQ(ParseVary("x=0:1:0.3").values, (std::vector<std::string>{"0", "0.3", "0.6", "0.9"}));
  // Linked keys; YAML lists and maps are one value each.
  a = ParseVary("world.tags[0].size_m+world.tags[1].size_m=1,2");
  EXPECT_EQ(a.keys, (std::vector<std::string>{"world.tags[0].size_m", "world.tags[1].size_m"}));
  EXPECT_EQ(a.Name(), "world.tags[0].size_m+world.tags[1].size_m");
  EXPECT_EQ(ParseVary("estimator.methods=[paper,joint],[usual]").values,
            (std::vector<std::string>{"[paper,joint]", "[usual]"}));
  EXPECT_EQ(ParseVary("camera.distortion={k1: 0, k2: 0},{k1: -0.1}").values.size(), 2u);
  EXPECT_EQ(ParseVary("estimator.linearization=paper_single,iterated").values.size(), 2u);
}

TEST(ParseVary, ErrorsNameTheVaryAndSayWhatWouldFixIt) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      ParseVary(text);
    } catch (const scenes::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error("sensors.sigma_px"), HasSubstr("--vary sensors.sigma_px: expected KEY=V1,V2"));
  EXPECT_THAT(error("=1,2"), HasSubstr("empty key before '='"));
  EXPECT_THAT(error("x="), HasSubstr("no values after '='"));
  EXPECT_THAT(error("x=1,,2"), HasSubstr("an empty value in the list"));
  EXPECT_THAT(error("x=1,2,1"), HasSubstr("the value 1 is listed twice"));
  EXPECT_THAT(error("x=0:1"), HasSubstr("a range is START:STOP:STEP, three numbers"));
  EXPECT_THAT(error("x=0:1:a"), HasSubstr("three numbers"));
  EXPECT_THAT(error("x=0:1:0"), HasSubstr("does not lead from START to STOP"));
  EXPECT_THAT(error("x=0:1:-0.1"), HasSubstr("with the sign of STOP - START"));
  EXPECT_THAT(error("x=0:1:1e-9"), HasSubstr("over the limit of 10000 points"));
  EXPECT_THAT(error("x+x=1"), HasSubstr("the key x is named twice"));
}

TEST(GridPoints, FirstAxisSlowestEveryKeySetOnce) {
  const std::vector<SweepAxis> axes = {ParseVary("a=1,2"), ParseVary("b+c=x,y,z")};
  const std::vector<StudyPoint> p = GridPoints(axes, SourceMode::kSynthetic);
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0].overrides, (std::vector<std::string>{"a=1", "b=x", "c=x"}));
  EXPECT_EQ(p[1].values, (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(p[3].values, (std::vector<std::string>{"2", "x"}));
  EXPECT_THROW(GridPoints({ParseVary("a=1"), ParseVary("b+a=2")}, SourceMode::kSynthetic),
               scenes::InputError);
  EXPECT_THROW(GridPoints({ParseVary("a=0:999:1"), ParseVary("b=0:10:1")}, SourceMode::kSynthetic),
               scenes::InputError);
  EXPECT_THROW(GridPoints({}, SourceMode::kSynthetic), scenes::InputError);
}

// Acceptance: a synthetic pixel-noise sweep at flight-test noise. Every point
// draws the same noise (common random numbers), scaled by its sigma_px.
TEST(Sweep, PixelNoiseAtFlightTestNoiseIsMonotoneAndTheJointMeetsTheCrlb) {
  std::vector<std::string> sets = FlightTestNoise();
  sets.push_back("estimator.methods=[paper,joint]");
  const StudyResult r = Sweep(Paper("overflight"), sets, {"sensors.sigma_px=0,0.5,1,2,4,8"}, 150);
  ASSERT_EQ(r.results.size(), 6u);
  for (const char* method : {"paper", "joint"}) {
    for (const char* q : {"horizontal_m", "up_m", "h_m", "yaw_bias_deg"}) {
      for (size_t k = 0; k + 1 < r.results.size(); ++k) {
        const nlohmann::json& a = Figure(r, k, method, q);
        const nlohmann::json& b = Figure(r, k + 1, method, q);
        ASSERT_EQ(a["count"], 150) << method << " " << q;
        // Monotone within Monte Carlo error: a later point may sit below an
        // earlier one by at most twice the standard error of the difference.
        const double se = std::hypot(a["rms_se"].get<double>(), b["rms_se"].get<double>());
        EXPECT_GE(b["rms"].get<double>(), a["rms"].get<double>() - 2.0 * se)
            << method << " " << q << " from point " << k;
      }
    }
  }
  // The joint estimator within 1.25 x the Cramer-Rao bound of delta psi and h
  // at every point that has a bound (it needs every sigma > 0: not at
  // sigma_px = 0, where the study says so with a null).
  EXPECT_TRUE(Figure(r, 0, "joint", "h_m")["crlb_sigma"].is_null());
  for (size_t k = 1; k < r.results.size(); ++k) {
    for (const char* q : {"yaw_bias_deg", "h_m"}) {
      const nlohmann::json& f = Figure(r, k, "joint", q);
      ASSERT_TRUE(f["crlb_sigma"].is_number()) << q << " at point " << k;
      const double ratio = f["rms"].get<double>() / f["crlb_sigma"].get<double>();
      std::printf("[ crlb ] sigma_px %s: joint %s rms / CRLB = %.3f\n",
                  r.points[k].values[0].c_str(), q, ratio);
      EXPECT_LT(ratio, 1.25) << q << " at sigma_px " << r.points[k].values[0];
    }
  }
}

// Acceptance: the noise-free point recovers what the estimator's noise-free
// tests pin (tests/harness/evaluation/evaluation_test.cpp): the truth to 1e-6 with the
// iterated linearisation, the paper's single linearisation's residual bias.
TEST(Sweep, NoiseFreePointMatchesTheEstimatorsNoiseFreeTests) {
  for (const char* maneuver : {"overflight", "loiter"}) {
    const scenes::Scenario s = scenes::LoadScenario(Paper(maneuver));
    const StudyResult r =
        Sweep(Paper(maneuver),
              {"sensors.sigma_horizontal_m=0", "sensors.sigma_baro_m=0", "sensors.sigma_yaw_deg=0",
               "sensors.sigma_pitch_deg=0", "sensors.sigma_roll_deg=0",
               "estimator.fixed_point_tolerance_deg=1e-10"},
              {"sensors.sigma_px=0", "estimator.linearization=iterated,paper_single"}, 2);
    ASSERT_EQ(r.results.size(), 2u);
    const double target_scale = s.target.p_in_nav.norm() + 1.0;
    for (const char* method : {"paper", "joint", "joint_fused"}) {
      EXPECT_LT(Figure(r, 0, method, "yaw_bias_deg")["max"].get<double>(),
                1e-6 * s.sensors.yaw_bias_deg)
          << maneuver << " " << method;
      EXPECT_LT(Figure(r, 0, method, "h_m")["max"].get<double>(), 1e-6 * s.flight.altitude_m)
          << maneuver << " " << method;
      for (const char* q : {"north_m", "east_m", "up_m"}) {
        EXPECT_LT(Figure(r, 0, method, q)["max"].get<double>(), 1e-6 * target_scale)
            << maneuver << " " << method << " " << q;
      }
    }
    const double residual = Figure(r, 1, "paper", "yaw_bias_deg")["max"].get<double>();
    EXPECT_GT(residual, 0.5) << maneuver;
    EXPECT_LT(residual, 3.0) << maneuver;
    EXPECT_GT(Figure(r, 1, "usual", "horizontal_m")["max"].get<double>(), 10.0) << maneuver;
  }
}

TEST(Sweep, SameBytesForAnyThreadCountAndAfterAnInterruptAndResume) {
  const std::vector<std::string> sets = {"estimator.methods=[usual,paper,joint]"};
  const std::vector<SweepAxis> axes = {ParseVary("sensors.sigma_px=0.5,1,2")};
  const std::vector<StudyPoint> points = GridPoints(axes, SourceMode::kSynthetic);
  StudyOptions o;
  o.runs = 12;
  o.threads = 1;
  const StudyResult one = RunStudy(Paper("overflight"), sets, axes, points, o);
  o.threads = 2;
  const StudyResult two = RunStudy(Paper("overflight"), sets, axes, points, o);
  const std::string csv = StudyCsv(one);
  EXPECT_EQ(csv, StudyCsv(two));
  nlohmann::json a = StudyJson(one, {}), b = StudyJson(two, {});
  a.erase("execution");
  b.erase("execution");
  EXPECT_EQ(a.dump(), b.dump());

  // Stopped after 20 runs: the first point is finished, the second half done.
  const std::string dir = TempDir("resume");
  o.journal_dir = dir;
  std::atomic<bool> stop{false};
  o.stop = &stop;
  o.on_progress = [&stop](const harness::StudyProgress& p) {
    if (p.runs_done >= 20) stop = true;
  };
  const StudyResult first = RunStudy(Paper("overflight"), sets, axes, points, o);
  EXPECT_TRUE(first.interrupted);
  ASSERT_EQ(first.results.size(), 1u);
  EXPECT_LT(first.runs_computed, 36);
  // The journal is claimed: neither a fresh start nor another study may use it.
  EXPECT_THROW(RunStudy(Paper("overflight"), sets, axes, points, o), OutputPathError);
  o.resume = true;
  const std::vector<SweepAxis> other = {ParseVary("sensors.sigma_px=0.5,1,3")};
  try {
    RunStudy(Paper("overflight"), sets, other, GridPoints(other, SourceMode::kSynthetic), o);
    ADD_FAILURE() << "resumed into another study";
  } catch (const OutputPathError& e) {
    EXPECT_THAT(e.what(), HasSubstr("belongs to another study"));
  }
  stop = false;
  o.on_progress = nullptr;
  const StudyResult rest = RunStudy(Paper("overflight"), sets, axes, points, o);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(rest.points_reused, 1);                             // never run again
  EXPECT_EQ(first.runs_computed + rest.runs_computed, 3 * 12);  // no run twice
  EXPECT_EQ(rest.runs_resumed, first.runs_computed - 12);       // the unfinished point's
  EXPECT_EQ(StudyCsv(rest), csv);
  nlohmann::json c = StudyJson(rest, {});
  c.erase("execution");
  EXPECT_EQ(c.dump(), a.dump());
  RemoveStudyJournal(dir);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(Sweep, BadPointNamesItsOverridesBeforeAnyRun) {
  try {
    Sweep(Paper("overflight"), {}, {"sensors.sigma_px=1,-1"}, 100000);
    ADD_FAILURE() << "no error";
  } catch (const scenes::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--vary point 1 of 2 (sensors.sigma_px=-1): "));
    EXPECT_THAT(e.what(), HasSubstr("sensors.sigma_px must be >= 0 (got -1)"));
  }
  try {
    Sweep(Paper("overflight"), {"sensors.sigma_px=2"}, {"sensors.sigma_px=1"}, 1);
    ADD_FAILURE() << "no error";
  } catch (const scenes::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set sensors.sigma_px=2 and --vary sensors.sigma_px both"));
  }
  EXPECT_THROW(Sweep(Paper("overflight"), {}, {"world.tags[0].size_m=1"}, 1), scenes::InputError);
}

TEST(Sweep, SweepsAListItemAndRecordsWhatItRan) {
  const std::string tags = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/loiter_tags.yaml";
  const StudyResult r =
      Sweep(tags, {"estimator.methods=[usual]"}, {"world.tags[1].size_m=1,2.5"}, 1);
  ASSERT_EQ(r.results.size(), 2u);
  const nlohmann::json& p = r.results[1].record;
  EXPECT_EQ(p["values"]["world.tags[1].size_m"], 2.5);
  const scenes::Scenario resolved =
      scenes::LoadScenarioFromString(p["resolved_scenario"].get<std::string>(), "resolved.yaml");
  EXPECT_DOUBLE_EQ(resolved.world.tags[1].size_m, 2.5);
  EXPECT_EQ(resolved.estimator.methods, std::vector<std::string>{"usual"});
  EXPECT_THAT(StudyCsv(r), HasSubstr("point,world.tags[1].size_m,mode,method,quantity,"));
}

TEST(Budget, PointsTurnOneSourceOnWithTheNoiseModelPinned) {
  const scenes::Scenario s = scenes::LoadScenario(Paper("loiter"), {"sensors.sigma_roll_deg=0"});
  const std::vector<StudyPoint> points = BudgetPoints(s, SourceMode::kSynthetic);
  std::vector<std::string> labels;
  for (const StudyPoint& p : points) labels.push_back(p.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"gps_horizontal", "baro", "ahrs_yaw", "ahrs_pitch",
                                              "yaw_bias", "pixel", "all"}));
  EXPECT_EQ(AbsentSources(s, SourceMode::kSynthetic), std::vector<std::string>{"ahrs_roll"});
  for (const StudyPoint& p : points) {
    std::vector<std::string> sets = {"sensors.sigma_roll_deg=0"};
    sets.insert(sets.end(), p.overrides.begin(), p.overrides.end());
    const scenes::Scenario x = scenes::LoadScenario(Paper("loiter"), sets);
    const scenes::SensorSpec assumed = x.estimator.noise_model.Applied(x.sensors);
    EXPECT_EQ(assumed.sigma_yaw_deg, s.sensors.sigma_yaw_deg) << p.label;
    EXPECT_EQ(assumed.sigma_px, s.sensors.sigma_px) << p.label;
    EXPECT_EQ(assumed.sigma_horizontal_m, s.sensors.sigma_horizontal_m) << p.label;
    const bool all = p.label == "all";
    EXPECT_EQ(x.sensors.sigma_baro_m, all || p.label == "baro" ? 1.5 : 0.0) << p.label;
    EXPECT_EQ(x.sensors.yaw_bias_deg, all || p.label == "yaw_bias" ? 30.0 : 0.0) << p.label;
    EXPECT_EQ(x.sensors.sigma_px, all || p.label == "pixel" ? 1.0 : 0.0) << p.label;
  }
  // Rendered: the detection source and all are rendered, the others not.
  const std::vector<StudyPoint> rendered = BudgetPoints(s, SourceMode::kRendered);
  EXPECT_EQ(rendered[rendered.size() - 2].label, "detection");
  EXPECT_EQ(rendered[rendered.size() - 2].mode, SourceMode::kRendered);
  EXPECT_EQ(rendered.back().mode, SourceMode::kRendered);
  EXPECT_EQ(rendered.front().mode, SourceMode::kSynthetic);
}

// The budget's variance ratios on the loiter at flight-test noise (or with
// `extra` added), `runs` a point: method -> quantity -> {plain, paired}.
std::map<std::string, std::map<std::string, std::pair<double, double>>> LoiterBudget(
    const std::vector<std::string>& extra, int runs, const JointMethodOptions& joint = {}) {
  std::vector<std::string> sets = FlightTestNoise();
  sets.insert(sets.end(), extra.begin(), extra.end());
  const scenes::Scenario s = scenes::LoadScenario(Paper("loiter"), sets);
  StudyOptions o;
  o.command = "budget";
  o.keep_run_errors = true;
  o.runs = runs;
  o.joint_methods = joint;
  const StudyResult r =
      RunStudy(Paper("loiter"), sets, {}, BudgetPoints(s, SourceMode::kSynthetic), o);
  EXPECT_EQ(r.results.size(), 8u);
  EXPECT_THAT(BudgetCsv(r), HasSubstr("\nsum_of_sources,,"));
  EXPECT_THAT(BudgetTable(r, {}), HasSubstr("all together"));
  const nlohmann::json b = BudgetJson(r, AbsentSources(s, SourceMode::kSynthetic));
  std::map<std::string, std::map<std::string, std::pair<double, double>>> out;
  for (const auto& [method, qs] : b["methods"].items()) {
    for (const auto& [q, f] : qs.items()) {
      out[method][q] = {f["variance_ratio"].get<double>(),
                        f["paired_variance_ratio"].get<double>()};
      std::printf(
          "[ budget ] %s %s: variance of all / sum of the single sources' = %.3f (plain), "
          "%.3f (paired, %d runs)\n",
          method.c_str(), q.c_str(), out[method][q].first, out[method][q].second,
          f["paired_runs"].get<int>());
    }
  }
  return out;
}

// Acceptance: at flight-test noise the variance of all sources together is
// the sum of the single sources' variances within 20%, wherever the error
// is linear in the noise. Checked on the paired ratio (budget.h): the plain
// ratio of the variances carries the sampling covariances of independent
// sources, about 1/sqrt(runs) (+-0.14 at 50 runs), which the paired one, run
// by run, does not; both estimate the same ratio, and both are printed.
// Two quantities are not linear in the noise, by construction, and the
// paired ratio shows it: the paper's delta psi, from eq (7) linearised once
// at the measured yaw, 30 deg from the truth (with the bias off, in the
// single-source points, it is linearised at the truth: another noise gain),
// and joint_fused's target, fused with a Cauchy loss that weighs each
// residual by its size. Each is pinned to its side of 1 here, and shown
// additive once its cause is removed (the iterated linearisation; least
// squares for the fusion).
TEST(Budget, VariancesAddUpOnTheLoiterAtFlightTestNoise) {
#ifdef GEOLOC_SANITIZE
  // Under the sanitizers (about 10x slower here) a few runs a point take the
  // same code (every budget point, both ratios, the CSV, JSON and table);
  // the 20% bounds need the release suite's 50 and 20 runs: the plain
  // ratio's spread is about 1/sqrt(runs).
  const int runs = 6, linear_runs = 4;
  const bool check_ratios = false;
#else
  const int runs = 50, linear_runs = 20;
  const bool check_ratios = true;
#endif
  const auto r = LoiterBudget({"estimator.methods=[usual,paper,joint,joint_fused]"}, runs);
  JointMethodOptions least_squares;
  least_squares.fusion.loss = estimator::RobustLoss::kNone;
  const auto linear =
      LoiterBudget({"estimator.methods=[paper,joint_fused]", "estimator.linearization=iterated"},
                   linear_runs, least_squares);
  if (!check_ratios) return;
  for (const auto& [method, qs] : r) {
    for (const auto& [q, ratio] : qs) {
      const bool nonlinear = (method == "paper" && q == "yaw_bias_deg") ||
                             (method == "joint_fused" && q == "horizontal_m");
      if (nonlinear) continue;
      EXPECT_GT(ratio.second, 0.8) << method << " " << q;
      EXPECT_LT(ratio.second, 1.2) << method << " " << q;
    }
  }
  EXPECT_LT(r.at("paper").at("yaw_bias_deg").second, 1.0);
  EXPECT_GT(r.at("joint_fused").at("horizontal_m").second, 1.0);
  for (const auto& [method, qs] : linear) {
    for (const auto& [q, ratio] : qs) {
      EXPECT_GT(ratio.second, 0.8) << method << " " << q << " (iterated, least squares)";
      EXPECT_LT(ratio.second, 1.2) << method << " " << q << " (iterated, least squares)";
    }
  }
}

}  // namespace
}  // namespace geoloc::harness
