// The map exports of `geoloc run`: estimate.geojson parsed back and held to
// RFC 7946, and the numbers behind the KML and CoT (error ellipse, CE90,
// LE90, simulated time). The XML files are parsed with a real XML parser in
// tests/cli/exports.sh.
#include "geoloc/harness/outputs/geo_exports.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "geoloc/estimator/consistency.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/random/random.h"
#include "geoloc/scenes/geodetic.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {

using scenes::Wgs84;
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct FlownRun {
  scenes::Scenario scenario;
  Observations obs;
  RunResult result;
};

FlownRun PaperOverflight(std::uint64_t seed = 1) {
  FlownRun r;
  r.scenario =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  SyntheticObservationSource source(r.scenario, seed, 0);
  r.obs = CollectObservations(r.scenario, source);
  r.result = EstimateAndScore(r.scenario, r.obs, 0);
  return r;
}

std::set<std::string> Members(const json& j) {
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  return keys;
}

// An RFC 7946 position as this exporter writes it: [longitude, latitude,
// ellipsoidal height], in range.
void ExpectPosition(const json& p) {
  ASSERT_TRUE(p.is_array());
  ASSERT_EQ(p.size(), 3u);
  for (const json& x : p) ASSERT_TRUE(x.is_number());
  EXPECT_GE(p[0].get<double>(), -180.0);
  EXPECT_LE(p[0].get<double>(), 180.0);
  EXPECT_GE(p[1].get<double>(), -90.0);
  EXPECT_LE(p[1].get<double>(), 90.0);
}

void ExpectAt(const json& position, const Wgs84& w) {
  EXPECT_NEAR(position[0].get<double>(), w.longitude_deg, 1e-9);
  EXPECT_NEAR(position[1].get<double>(), w.latitude_deg, 1e-9);
  EXPECT_NEAR(position[2].get<double>(), w.height_m, 1e-6);
}

TEST(GeoJson, FollowsRfc7946AndPlacesEveryEstimate) {
  const FlownRun r = PaperOverflight();
  const GeoExports e = FormatGeoExports(r.scenario, r.obs, r.result, {"9.9", "abc", 1});
  const json fc = json::parse(e.geojson);
  EXPECT_EQ(Members(fc), (std::set<std::string>{"type", "features"}));  // no "crs" (RFC 7946 4)
  EXPECT_EQ(fc["type"], "FeatureCollection");
  const auto& origin = r.scenario.geodetic_origin;
  // The origin's latitude and longitude differ by 100 degrees, so a swapped
  // pair would be caught below.
  ASSERT_GT(std::abs(origin.longitude_deg - origin.latitude_deg), 10.0);
  int estimates = 0, truths = 0, tracks = 0;
  for (const json& f : fc["features"]) {
    EXPECT_EQ(Members(f), (std::set<std::string>{"type", "geometry", "properties"}));
    EXPECT_EQ(f["type"], "Feature");
    const json& g = f["geometry"];
    EXPECT_EQ(Members(g), (std::set<std::string>{"type", "coordinates"}));
    const json& props = f["properties"];
    const std::string role = props["role"];
    if (g["type"] == "LineString") {
      ++tracks;
      EXPECT_EQ(role, "flight_track");
      ASSERT_EQ(g["coordinates"].size(), r.obs.frames.size());
      for (size_t k = 0; k < r.obs.frames.size(); ++k) {
        ExpectPosition(g["coordinates"][k]);
        ExpectAt(g["coordinates"][k], Wgs84FromNed(origin, r.obs.frames[k].nav.p_in_nav));
      }
      EXPECT_EQ(props["height_datum"], "WGS84 ellipsoid");
      EXPECT_EQ(props["seed"], 1);
      EXPECT_EQ(props["version"], "9.9");
      continue;
    }
    ASSERT_EQ(g["type"], "Point");
    ExpectPosition(g["coordinates"]);
    EXPECT_NEAR(g["coordinates"][0].get<double>(), origin.longitude_deg, 0.01);
    EXPECT_NEAR(g["coordinates"][1].get<double>(), origin.latitude_deg, 0.01);
    if (props["truth"].get<bool>()) {
      ++truths;
      EXPECT_EQ(Members(props), (std::set<std::string>{"role", "truth"}));
      const Eigen::Vector3d& p =
          role == "goi" ? r.scenario.goi.p_in_nav : r.scenario.target.p_in_nav;
      ExpectAt(g["coordinates"], Wgs84FromNed(origin, p));
      continue;
    }
    ++estimates;
    EXPECT_EQ(role, "target_estimate");
    const MethodResult* m = r.result.Find(props["method"].get<std::string>());
    ASSERT_NE(m, nullptr);
    ASSERT_TRUE(m->ok);
    ExpectAt(g["coordinates"], Wgs84FromNed(origin, m->target_in_nav));
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(props["error_ned_m"][i].get<double>(), m->target_error_ned_m[i]);
    }
    std::set<std::string> want = {"role", "truth", "method", "error_ned_m", "horizontal_error_m"};
    if (m->has_covariance) {
      want.insert({"error_ellipse", "covariance_ned_m2", "ce90_m", "le90_m"});
      const json& el = props["error_ellipse"];
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(
          m->target_covariance_ned_m2.topLeftCorner<2, 2>());
      EXPECT_NEAR(el["semi_major_m"].get<double>(), std::sqrt(eig.eigenvalues()(1)), 1e-9);
      EXPECT_NEAR(el["semi_minor_m"].get<double>(), std::sqrt(eig.eigenvalues()(0)), 1e-9);
      EXPECT_EQ(el["sigma"], 1);
      for (int i = 0; i < 9; ++i) {
        EXPECT_DOUBLE_EQ(props["covariance_ned_m2"][i / 3][i % 3].get<double>(),
                         m->target_covariance_ned_m2(i / 3, i % 3));
      }
    }
    EXPECT_EQ(Members(props), want);
  }
  EXPECT_EQ(tracks, 1);
  EXPECT_EQ(truths, 2);
  int ok = 0;
  for (const MethodResult& m : r.result.methods) ok += m.ok;
  EXPECT_EQ(estimates, ok);
}

TEST(GeoExports, SameScenarioAndSeedGiveTheSameBytes) {
  const FlownRun a = PaperOverflight(3), b = PaperOverflight(3);
  const GeoExports x = FormatGeoExports(a.scenario, a.obs, a.result, {"1", "r", 3});
  const GeoExports y = FormatGeoExports(b.scenario, b.obs, b.result, {"1", "r", 3});
  EXPECT_EQ(x.geojson, y.geojson);
  EXPECT_EQ(x.kml, y.kml);
  EXPECT_EQ(x.cot, y.cot);
  EXPECT_FALSE(x.cot.empty());
}

TEST(MethodResult, JointFusedCarriesTheCovarianceItsNeesUses) {
  const FlownRun r = PaperOverflight();
  const MethodResult* fused = r.result.Find("joint_fused");
  ASSERT_TRUE(fused && fused->ok);
  ASSERT_TRUE(fused->has_covariance);
  const Eigen::Matrix3d& c = fused->target_covariance_ned_m2;
  EXPECT_TRUE(c.isApprox(c.transpose()));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(estimator::Nees(fused->target_error_ned_m, c), fused->nees, 1e-9 * fused->nees);
  for (const char* name : {"usual", "terrain", "paper", "joint"}) {
    EXPECT_FALSE(r.result.Find(name)->has_covariance) << name;
  }
}

// A NED covariance whose horizontal block has 1-sigma axes a (major) and b
// at `deg` clockwise from north, and sigma_down `c`.
Eigen::Matrix3d Covariance(double a, double b, double deg, double c) {
  const double t = deg * kPi / 180.0;
  Eigen::Matrix2d R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);  // north axis towards east
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.topLeftCorner<2, 2>() = R * Eigen::Vector2d(a * a, b * b).asDiagonal() * R.transpose();
  cov(2, 2) = c * c;
  return cov;
}

TEST(ErrorEllipse, AxesAndOrientationClockwiseFromNorth) {
  for (const double deg : {0.0, 30.0, 90.0, 135.0, 179.0}) {
    const HorizontalEllipse e = EllipseFromCovariance(Covariance(3.0, 1.0, deg, 2.0));
    EXPECT_NEAR(e.semi_major_m, 3.0, 1e-12);
    EXPECT_NEAR(e.semi_minor_m, 1.0, 1e-12);
    EXPECT_NEAR(e.orientation_deg, deg, 1e-9);
  }
  // Major axis towards north-east: north and east errors rise together.
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  c(0, 1) = c(1, 0) = 0.5;
  EXPECT_NEAR(EllipseFromCovariance(c).orientation_deg, 45.0, 1e-9);
}

// The empirical 90% quantile of |e_horizontal| over draws from the
// covariance.
double MonteCarloCe90(const Eigen::Matrix3d& cov, int draws) {
  const Eigen::Matrix2d L = cov.topLeftCorner<2, 2>().llt().matrixL();
  Random rng(20240611, 0, 0);
  std::vector<double> r(draws);
  for (double& x : r) {
    const double a = rng.Gaussian(), b = rng.Gaussian();  // in this order
    x = (L * Eigen::Vector2d(a, b)).norm();
  }
  std::nth_element(r.begin(), r.begin() + draws * 9 / 10, r.end());
  return r[draws * 9 / 10];
}

TEST(Ce90, MatchesAMonteCarloOfTheGaussianToOnePercent) {
  const Eigen::Matrix3d cases[] = {Covariance(2.0, 2.0, 0.0, 1.0), Covariance(3.0, 1.0, 30.0, 1.0),
                                   Covariance(5.0, 0.5, 120.0, 1.0),
                                   Covariance(1.0, 0.01, 70.0, 1.0)};
  for (const Eigen::Matrix3d& c : cases) {
    const double mc = MonteCarloCe90(c, 400000);
    EXPECT_NEAR(Ce90FromCovariance(c), mc, 0.01 * mc) << c;
  }
}

TEST(Ce90, ClosedFormsAtTheTwoLimits) {
  // Circular: R = sigma sqrt(2 ln 10) = 2.1460 sigma.
  EXPECT_NEAR(Ce90FromCovariance(Covariance(4.0, 4.0, 0.0, 1.0)),
              4.0 * std::sqrt(2.0 * std::log(10.0)), 1e-9);
  // A line: the two-sided 90% quantile of a 1-D Gaussian, 1.6449 sigma.
  EXPECT_NEAR(Ce90FromCovariance(Covariance(4.0, 0.0, 10.0, 1.0)), 4.0 * 1.6448536269514722, 1e-6);
  EXPECT_EQ(Ce90FromCovariance(Eigen::Matrix3d::Zero()), 0.0);
}

TEST(Le90, IsTheTwoSidedNinetyPercentOfSigmaDown) {
  // 1.6449 is Phi^-1(0.95) = 1.64485... to four places.
  EXPECT_NEAR(Le90FromCovariance(Covariance(3.0, 1.0, 0.0, 2.5)), 1.6449 * 2.5, 2.5 * 1e-4);
  // And against draws: 90% of |e_down| lie within it.
  Random rng(7, 0, 0);
  const double le = Le90FromCovariance(Covariance(1.0, 1.0, 0.0, 2.5));
  int inside = 0;
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) inside += std::abs(2.5 * rng.Gaussian()) <= le;
  EXPECT_NEAR(inside / static_cast<double>(draws), 0.9, 0.003);
}

TEST(SimulatedTime, IsTheFixedEpochPlusFlightTime) {
  EXPECT_EQ(SimulatedTimeIso8601(0.0), "2000-01-01T00:00:00.000Z");
  EXPECT_EQ(SimulatedTimeIso8601(33.25), "2000-01-01T00:00:33.250Z");
  EXPECT_EQ(SimulatedTimeIso8601(3600.0 + 61.0006), "2000-01-01T01:01:01.001Z");
  EXPECT_EQ(SimulatedTimeIso8601(59 * 86400.0 + 1.5), "2000-02-29T00:00:01.500Z");  // leap year
  EXPECT_EQ(SimulatedTimeIso8601(366 * 86400.0), "2001-01-01T00:00:00.000Z");
}

TEST(CursorOnTarget, PrefersJointFusedThenJointThenPaper) {
  RunResult r;
  for (const char* name : {"usual", "paper", "joint", "joint_fused"}) {
    r.methods.push_back({});
    r.methods.back().name = name;
    r.methods.back().ok = true;
  }
  EXPECT_EQ(BestTargetEstimate(r)->name, "joint_fused");
  r.methods[3].ok = false;
  EXPECT_EQ(BestTargetEstimate(r)->name, "joint");
  r.methods[2].ok = false;
  EXPECT_EQ(BestTargetEstimate(r)->name, "paper");
  r.methods[1].ok = false;
  EXPECT_EQ(BestTargetEstimate(r), nullptr);  // "usual" is never reported as the fix
}

TEST(RunOutputs, EstimateJsonNamesVersionSeedAndHeightDatum) {
  const FlownRun r = PaperOverflight();
  const RunOutputs o =
      FormatRunOutputs(r.scenario, r.obs, r.result, "synthetic", "", {"0.1.0", "abc1234-dirty", 1});
  const json j = json::parse(o.estimate_json);
  EXPECT_EQ(j["version"], "0.1.0");
  EXPECT_EQ(j["source_revision"], "abc1234-dirty");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["methods"]["paper"]["target_wgs84"]["height_datum"], "WGS84 ellipsoid");
  EXPECT_TRUE(j["methods"]["paper"]["target_wgs84"].contains("height_m"));
}

}  // namespace
}  // namespace geoloc::harness
