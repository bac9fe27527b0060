#include "geoloc/harness/pipeline/expectations.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geoloc/scenes/input_file.h"
#include "geoloc/util/text.h"

namespace geoloc::harness {
namespace {

using util::Trim;

constexpr const char* kSyntax =
    "expected METHOD.FIELD OP NUMBER with OP one of < <= > >= == (e.g. "
    "'joint_fused.horizontal_error_m < 6')";

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

[[noreturn]] void Bad(const std::string& text, const std::string& why) {
  throw scenes::InputError("--expect '" + text + "': " + why);
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The operator at `pos` and its length; throws on '=', '!=' and the like.
std::pair<CompareOp, size_t> ParseOp(const std::string& text, size_t pos) {
  const std::string two = text.substr(pos, 2);
  if (two == "<=") return {CompareOp::kLessEqual, 2};
  if (two == ">=") return {CompareOp::kGreaterEqual, 2};
  if (two == "==") return {CompareOp::kEqual, 2};
  if (text[pos] == '<') return {CompareOp::kLess, 1};
  if (text[pos] == '>') return {CompareOp::kGreater, 1};
  if (two == "=" || (two[0] == '=' && two[1] != '<' && two[1] != '>')) {
    Bad(text, "a lone '=' is not an operator (equality is ==); " + std::string(kSyntax));
  }
  Bad(text, "unknown operator '" + two + "'; " + kSyntax);
}

// A finite decimal number, read the same in every locale.
double ParseBound(const std::string& text, const std::string& number) {
  const std::string digits = !number.empty() && number[0] == '+' ? number.substr(1) : number;
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (digits.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    Bad(text, "the bound '" + number + "' is not a finite number; " + kSyntax);
  }
  return value;
}

bool Compare(double value, CompareOp op, double bound) {
  switch (op) {
    case CompareOp::kLess:
      return value < bound;
    case CompareOp::kLessEqual:
      return value <= bound;
    case CompareOp::kGreater:
      return value > bound;
    case CompareOp::kGreaterEqual:
      return value >= bound;
    case CompareOp::kEqual:
      return value == bound;
  }
  return false;
}

bool IsCalibrationField(const std::string& field) {
  return field == "yaw_bias_error_deg" || field == "abs_yaw_bias_error_deg" ||
         field == "h_error_m" || field == "abs_h_error_m";
}

// The field's value for a method that succeeded.
double FieldValue(const std::string& field, const MethodResult& m) {
  const Eigen::Vector3d& e = m.target_error_ned_m;
  if (field == "horizontal_error_m") return std::hypot(e.x(), e.y());
  if (field == "vertical_error_m") return std::abs(e.z());
  if (field == "error_north_m") return e.x();
  if (field == "error_east_m") return e.y();
  if (field == "error_up_m") return 0.0 - e.z();
  if (field == "yaw_bias_error_deg") return m.yaw_bias_error_deg;
  if (field == "abs_yaw_bias_error_deg") return std::abs(m.yaw_bias_error_deg);
  if (field == "h_error_m") return m.h_error_m;
  if (field == "abs_h_error_m") return std::abs(m.h_error_m);
  return m.ok ? 1.0 : 0.0;  // "ok"; ParseExpectation admits no other field
}

std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

const char* CompareOpText(CompareOp op) {
  switch (op) {
    case CompareOp::kLess:
      return "<";
    case CompareOp::kLessEqual:
      return "<=";
    case CompareOp::kGreater:
      return ">";
    case CompareOp::kGreaterEqual:
      return ">=";
    case CompareOp::kEqual:
      return "==";
  }
  return "?";
}

std::string Expectation::Name() const {
  return method + "." + field + " " + CompareOpText(op) + " " + bound_text;
}

const std::vector<std::string>& ExpectationFields() {
  static const std::vector<std::string> fields = {"horizontal_error_m",
                                                  "vertical_error_m",
                                                  "error_north_m",
                                                  "error_east_m",
                                                  "error_up_m",
                                                  "yaw_bias_error_deg",
                                                  "abs_yaw_bias_error_deg",
                                                  "h_error_m",
                                                  "abs_h_error_m",
                                                  "ok"};
  return fields;
}

Expectation ParseExpectation(const std::string& text, const std::vector<std::string>& methods) {
  const size_t op_pos = text.find_first_of("<>=!");
  if (op_pos == std::string::npos) Bad(text, kSyntax);
  Expectation x;
  const auto [op, op_len] = ParseOp(text, op_pos);
  x.op = op;
  const std::string lhs = Trim(text.substr(0, op_pos));
  x.bound_text = Trim(text.substr(op_pos + op_len));
  const size_t dot = lhs.find('.');
  if (dot == std::string::npos || lhs.find('.', dot + 1) != std::string::npos) {
    Bad(text, "'" + lhs + "' is not METHOD.FIELD; " + kSyntax);
  }
  x.method = lhs.substr(0, dot);
  x.field = lhs.substr(dot + 1);
  if (!Contains(methods, x.method)) {
    Bad(text, "unknown method '" + x.method + "'; known methods: " + Join(methods));
  }
  if (!Contains(ExpectationFields(), x.field)) {
    Bad(text, "unknown field '" + x.field + "'; known fields: " + Join(ExpectationFields()));
  }
  x.bound = ParseBound(text, x.bound_text);
  return x;
}

std::string SignedBoundNote(const Expectation& x) {
  if (x.op != CompareOp::kLess && x.op != CompareOp::kLessEqual) return "";
  std::string magnitude;
  if (x.field == "yaw_bias_error_deg" || x.field == "h_error_m") {
    magnitude = "abs_" + x.field;
  } else if (x.field == "error_north_m" || x.field == "error_east_m") {
    magnitude = "horizontal_error_m";
  } else if (x.field == "error_up_m") {
    magnitude = "vertical_error_m";
  } else {
    return "";
  }
  return x.field + " is signed, so '" + x.Name() + "' also holds for any negative error; " +
         magnitude + " bounds its magnitude";
}

void CheckExpectationMethods(const std::vector<Expectation>& expectations,
                             const std::vector<std::string>& selected) {
  for (const Expectation& x : expectations) {
    if (!Contains(selected, x.method)) {
      Bad(x.Name(), "the scenario does not run '" + x.method + "' (estimator.methods: " +
                        Join(selected) + "); add it with --set 'estimator.methods=[...]'");
    }
  }
}

// The truth a field is scored against is known ("" when it is), else what is missing.
std::string MissingTruth(const std::string& field, const TruthKnown& known) {
  if (field == "ok") return "";
  if (field == "yaw_bias_error_deg" || field == "abs_yaw_bias_error_deg") {
    return known.yaw_bias ? "" : "truth.yaw_bias_deg";
  }
  if (field == "h_error_m" || field == "abs_h_error_m") return known.h ? "" : "truth.h_m";
  return known.points ? "" : "truth.goi and truth.target";
}

void CheckExpectationTruth(const std::vector<Expectation>& expectations, const TruthKnown& known) {
  for (const Expectation& x : expectations) {
    if (const std::string missing = MissingTruth(x.field, known); !missing.empty()) {
      Bad(x.Name(), x.field + " is scored against the truth, and the dataset has no " + missing +
                        "; only 'ok' and the fields of the truth it gives can be checked");
    }
  }
}

ExpectationOutcome EvaluateExpectation(const Expectation& x, const RunResult& result) {
  ExpectationOutcome o;
  o.expectation = x;
  const MethodResult* m = result.Find(x.method);
  if (!m) {
    o.detail = x.method + " did not run";
  } else if (!m->ok && x.field != "ok") {
    o.detail = x.method + " failed (" + m->reason + ")";
  } else if (IsCalibrationField(x.field) && !m->calibrates) {
    o.detail = x.method + " does not estimate the yaw bias and h";
  } else if (const std::string missing = MissingTruth(x.field, result.truth_known);
             !missing.empty()) {
    o.detail = "not scored: no " + missing;
  } else {
    o.measured = true;
    o.value = FieldValue(x.field, *m);
    o.passed = Compare(o.value, x.op, x.bound);
    o.detail = "measured " + Number(o.value);
  }
  return o;
}

std::string FormatOutcome(const ExpectationOutcome& o) {
  return std::string(o.passed ? "PASS " : "FAIL ") + o.expectation.Name() + ": " + o.detail;
}

std::string JUnitReport(const std::vector<ExpectationOutcome>& outcomes,
                        const std::vector<std::pair<std::string, std::string>>& properties,
                        const std::string& suite) {
  using util::XmlEscape;
  const auto failures = std::count_if(outcomes.begin(), outcomes.end(),
                                      [](const ExpectationOutcome& o) { return !o.passed; });
  std::ostringstream os;
  const std::string counts = "tests=\"" + std::to_string(outcomes.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"0\"";
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<testsuites name=\"geoloc\" " << counts << ">\n"
     << "  <testsuite name=\"" << XmlEscape(suite) << "\" " << counts << " skipped=\"0\">\n"
     << "    <properties>\n";
  for (const auto& [name, value] : properties) {
    os << "      <property name=\"" << XmlEscape(name) << "\" value=\"" << XmlEscape(value)
       << "\"/>\n";
  }
  os << "    </properties>\n";
  for (const ExpectationOutcome& o : outcomes) {
    const std::string name = XmlEscape(o.expectation.Name());
    os << "    <testcase classname=\"" << XmlEscape(suite + "." + o.expectation.method)
       << "\" name=\"" << name << "\">\n";
    if (o.passed) {
      os << "      <system-out>" << XmlEscape(o.detail) << "</system-out>\n";
    } else {
      const std::string message = XmlEscape(o.detail + ", expected " + o.expectation.Name());
      os << "      <failure type=\"expectation\" message=\"" << message << "\">" << message
         << "</failure>\n";
    }
    os << "    </testcase>\n";
  }
  os << "  </testsuite>\n</testsuites>\n";
  return os.str();
}

}  // namespace geoloc::harness
