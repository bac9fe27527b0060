// `geoloc run --expect`: the grammar, the known names in every error, each
// field's value and sign, and how a failed method counts.
#include "geoloc/harness/pipeline/expectations.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {
namespace {

const std::vector<std::string> kMethods = scenes::EstimatorSpec::AllMethods();

// The InputError's message, or "" when `text` parses.
std::string ParseError(const std::string& text) {
  try {
    ParseExpectation(text, kMethods);
  } catch (const scenes::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseExpectation, ReadsMethodFieldOperatorAndBound) {
  const Expectation x = ParseExpectation("joint_fused.horizontal_error_m < 6", kMethods);
  EXPECT_EQ(x.method, "joint_fused");
  EXPECT_EQ(x.field, "horizontal_error_m");
  EXPECT_EQ(x.op, CompareOp::kLess);
  EXPECT_EQ(x.bound, 6.0);
  EXPECT_EQ(x.Name(), "joint_fused.horizontal_error_m < 6");
  // Spaces are optional; every operator; signed and exponent bounds.
  const std::pair<const char*, CompareOp> ops[] = {
      {"paper.h_error_m<=-0.5", CompareOp::kLessEqual},
      {"paper.h_error_m>=+2", CompareOp::kGreaterEqual},
      {"paper.h_error_m>1e-3", CompareOp::kGreater},
      {"  paper.ok == 1 ", CompareOp::kEqual}};
  for (const auto& [text, op] : ops) EXPECT_EQ(ParseExpectation(text, kMethods).op, op) << text;
  EXPECT_EQ(ParseExpectation("paper.h_error_m<=-0.5", kMethods).bound, -0.5);
  EXPECT_EQ(ParseExpectation("paper.h_error_m>=+2", kMethods).bound, 2.0);
  EXPECT_EQ(ParseExpectation("paper.h_error_m>1e-3", kMethods).bound, 1e-3);
}

TEST(ParseExpectation, AnUnknownNameListsTheKnownOnes) {
  const std::string field = ParseError("paper.horizontal_err < 6");
  EXPECT_NE(field.find("unknown field 'horizontal_err'"), std::string::npos) << field;
  for (const std::string& f : ExpectationFields()) EXPECT_NE(field.find(f), std::string::npos) << f;
  const std::string method = ParseError("jointfused.horizontal_error_m < 6");
  EXPECT_NE(method.find("unknown method 'jointfused'"), std::string::npos) << method;
  for (const std::string& m : kMethods) EXPECT_NE(method.find(m), std::string::npos) << m;
}

TEST(ParseExpectation, RejectsBadSyntaxAndBounds) {
  for (const char* text :
       {"", "paper.ok", "paper.ok = 1", "paper.ok != 1", "paper.ok =< 1", "paper.ok < ",
        "paper.ok < six", "paper.ok < 1 2", "paper.ok < nan", "paper.ok < inf", "paper.ok < 0x10",
        "ok < 1", "a.b.c < 1", "paper.ok < < 1"}) {
    const std::string e = ParseError(text);
    EXPECT_NE(e.find(std::string("--expect '") + text + "'"), std::string::npos)
        << text << " -> " << e;
  }
}

TEST(CheckExpectationMethods, AMethodTheScenarioDoesNotRunIsBadInput) {
  const std::vector<Expectation> xs = {ParseExpectation("joint.ok == 1", kMethods)};
  EXPECT_NO_THROW(CheckExpectationMethods(xs, kMethods));
  EXPECT_THROW(CheckExpectationMethods(xs, {"paper"}), scenes::InputError);
}

RunResult Result() {
  RunResult r;
  MethodResult paper;
  paper.name = "paper";
  paper.ok = paper.calibrates = true;
  paper.target_error_ned_m = Eigen::Vector3d(3.0, -4.0, 2.0);  // 2 m low: up error -2
  paper.yaw_bias_error_deg = -1.5;
  paper.h_error_m = 0.25;
  MethodResult usual;
  usual.name = "usual";
  usual.ok = true;
  MethodResult joint;
  joint.name = "joint";
  joint.calibrates = true;
  joint.reason = "no_convergence";
  r.methods = {usual, paper, joint};
  return r;
}

double Measure(const std::string& field, const std::string& method = "paper") {
  const ExpectationOutcome o =
      EvaluateExpectation(ParseExpectation(method + "." + field + " < 1e9", kMethods), Result());
  EXPECT_TRUE(o.measured) << field;
  return o.value;
}

TEST(EvaluateExpectation, EachFieldWithItsSign) {
  EXPECT_DOUBLE_EQ(Measure("horizontal_error_m"), 5.0);
  EXPECT_DOUBLE_EQ(Measure("vertical_error_m"), 2.0);
  EXPECT_DOUBLE_EQ(Measure("error_north_m"), 3.0);
  EXPECT_DOUBLE_EQ(Measure("error_east_m"), -4.0);
  EXPECT_DOUBLE_EQ(Measure("error_up_m"), -2.0);
  EXPECT_DOUBLE_EQ(Measure("yaw_bias_error_deg"), -1.5);
  EXPECT_DOUBLE_EQ(Measure("abs_yaw_bias_error_deg"), 1.5);
  EXPECT_DOUBLE_EQ(Measure("h_error_m"), 0.25);
  EXPECT_DOUBLE_EQ(Measure("abs_h_error_m"), 0.25);
  EXPECT_DOUBLE_EQ(Measure("ok"), 1.0);
  EXPECT_DOUBLE_EQ(Measure("ok", "joint"), 0.0);  // a failed method's `ok` is measured
}

TEST(EvaluateExpectation, ComparesWithEachOperator) {
  const RunResult r = Result();
  auto passes = [&](const std::string& text) {
    return EvaluateExpectation(ParseExpectation(text, kMethods), r).passed;
  };
  EXPECT_TRUE(passes("paper.horizontal_error_m < 5.1"));
  EXPECT_FALSE(passes("paper.horizontal_error_m < 5"));
  EXPECT_TRUE(passes("paper.horizontal_error_m <= 5"));
  EXPECT_TRUE(passes("paper.horizontal_error_m >= 5"));
  EXPECT_FALSE(passes("paper.horizontal_error_m > 5"));
  EXPECT_TRUE(passes("paper.horizontal_error_m == 5"));
  EXPECT_TRUE(passes("paper.yaw_bias_error_deg < 1"));  // signed: -1.5 < 1
  EXPECT_FALSE(passes("paper.abs_yaw_bias_error_deg < 1"));
}

TEST(EvaluateExpectation, AFailedOrNonCalibratingMethodFails) {
  const RunResult r = Result();
  const ExpectationOutcome failed =
      EvaluateExpectation(ParseExpectation("joint.horizontal_error_m < 1e9", kMethods), r);
  EXPECT_FALSE(failed.passed);
  EXPECT_FALSE(failed.measured);
  EXPECT_NE(failed.detail.find("no_convergence"), std::string::npos) << failed.detail;
  const ExpectationOutcome usual =
      EvaluateExpectation(ParseExpectation("usual.abs_h_error_m < 1e9", kMethods), r);
  EXPECT_FALSE(usual.passed);
  EXPECT_FALSE(usual.measured);
  EXPECT_FALSE(
      EvaluateExpectation(ParseExpectation("terrain.ok == 0", kMethods), r).passed);  // absent
}

TEST(SignedBoundNote, WarnsOfAnUpperBoundOnASignedError) {
  EXPECT_NE(SignedBoundNote(ParseExpectation("paper.yaw_bias_error_deg < 2", kMethods))
                .find("abs_yaw_bias_error_deg"),
            std::string::npos);
  EXPECT_NE(
      SignedBoundNote(ParseExpectation("paper.error_up_m <= 2", kMethods)).find("vertical_error_m"),
      std::string::npos);
  EXPECT_EQ(SignedBoundNote(ParseExpectation("paper.abs_h_error_m < 2", kMethods)), "");
  EXPECT_EQ(SignedBoundNote(ParseExpectation("paper.h_error_m > -2", kMethods)), "");
}

}  // namespace
}  // namespace geoloc::harness
