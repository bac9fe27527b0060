#pragma once
// `geoloc run --expect 'METHOD.FIELD OP NUMBER'`: bounds a CI job puts on a
// run's result, and the JUnit report of them (`--junit FILE`). Pure
// functions: parsing throws scenes::InputError (exit 2) naming the
// expectation and listing the known names, so a typo fails before the
// flight; evaluation never throws. docs/outputs.md lists the fields.
#include <string>
#include <utility>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"

namespace geoloc::harness {

enum class CompareOp { kLess, kLessEqual, kGreater, kGreaterEqual, kEqual };
const char* CompareOpText(CompareOp op);  // "<", "<=", ">", ">=", "=="

struct Expectation {
  std::string method;  // "joint_fused"
  std::string field;   // "horizontal_error_m"
  CompareOp op = CompareOp::kLess;
  double bound = 0.0;
  std::string bound_text;    // the number as typed, for the report
  std::string Name() const;  // "joint_fused.horizontal_error_m < 6"
};

// The fields an expectation may name, in the order the help lists them.
const std::vector<std::string>& ExpectationFields();

// Parses "METHOD.FIELD OP NUMBER" (spaces optional). `methods`: the names a
// METHOD may be. Throws scenes::InputError on bad syntax, an unknown method
// or field, or a bound that is not a finite number.
Expectation ParseExpectation(const std::string& text, const std::vector<std::string>& methods);

// A warning for an upper bound on a signed error ("paper.yaw_bias_error_deg
// < 2" also holds for -10), naming the field that bounds the magnitude; ""
// when there is nothing to say.
std::string SignedBoundNote(const Expectation& expectation);

// Throws scenes::InputError when an expectation names a method the
// scenario does not run (`selected`: its estimator.methods).
void CheckExpectationMethods(const std::vector<Expectation>& expectations,
                             const std::vector<std::string>& selected);

// Throws scenes::InputError when an expectation needs truth that is not
// known (a dataset without truth: or part of it); `ok` needs none.
void CheckExpectationTruth(const std::vector<Expectation>& expectations, const TruthKnown& known);

struct ExpectationOutcome {
  Expectation expectation;
  bool passed = false;
  bool measured = false;  // the field has a value: the method succeeded and the field applies
  double value = 0.0;
  std::string detail;  // "measured 1.234", or why there is no value
};

// A failed method fails its expectations (only `ok` is measured: 0); a
// calibration field of a method that does not calibrate fails too, as does
// a field whose truth the run does not know (result.truth_known).
ExpectationOutcome EvaluateExpectation(const Expectation& expectation, const RunResult& result);

// "PASS joint_fused.horizontal_error_m < 6: measured 1.234".
std::string FormatOutcome(const ExpectationOutcome& outcome);

// A JUnit XML report: testsuite `suite` ("geoloc run", "geoloc estimate"),
// one testcase per expectation,
// a <failure> with the measured value for each that failed. `properties`
// (scenario, seed, ...) go in the suite's <properties>. No times, so the
// report of a scenario and seed is the same bytes every run.
std::string JUnitReport(const std::vector<ExpectationOutcome>& outcomes,
                        const std::vector<std::pair<std::string, std::string>>& properties,
                        const std::string& suite = "geoloc run");

}  // namespace geoloc::harness
