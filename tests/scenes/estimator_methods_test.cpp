// estimator.methods: the selection of estimators, from the file or --set.
#include <gtest/gtest.h>

#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::scenes {
namespace {

const std::string kPaper = std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml";

TEST(EstimatorMethods, DefaultRunsEveryMethod) {
  const Scenario s = LoadScenario(kPaper);
  EXPECT_EQ(s.estimator.methods, EstimatorSpec::AllMethods());
  for (const std::string& m : EstimatorSpec::AllMethods()) EXPECT_TRUE(s.estimator.Runs(m));
}

TEST(EstimatorMethods, OverrideSelectsASubset) {
  const Scenario s = LoadScenario(kPaper, {"estimator.methods=[joint, paper]"});
  EXPECT_TRUE(s.estimator.Runs("paper"));
  EXPECT_TRUE(s.estimator.Runs("joint"));
  EXPECT_FALSE(s.estimator.Runs("usual"));
}

void ExpectError(const std::vector<std::string>& sets, const std::string& fragment) {
  try {
    LoadScenario(kPaper, sets);
    FAIL() << "expected an error containing: " << fragment;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(EstimatorMethods, BadSelectionsAreClearErrors) {
  ExpectError({"estimator.methods=[paper, jiont]"}, "did you mean 'joint'");
  ExpectError({"estimator.methods=[paper, paper]"}, "listed twice");
  ExpectError({"estimator.methods=[]"}, "empty");
  ExpectError({"estimator.methods=paper"}, "expected a list");
}

}  // namespace
}  // namespace geoloc::scenes
