#pragma once
// Text helpers of the study commands (private to geoloc_harness_study): the
// swept values as typed, the CSV fields.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/util/text.h"

namespace geoloc::harness::study {

using util::Trim;
// The whole of `text` as a finite number, or nothing.
std::optional<double> Number(const std::string& text);
// A swept value in the JSON: a number when the text is one, else the text.
nlohmann::json Typed(const std::string& text);
// Splits at `sep` outside brackets, braces and quotes.
std::vector<std::string> SplitTopLevel(const std::string& text, char sep);
// "%.12g", with float dust next to zero (below 1e-12 * scale) swept away.
std::string RangeValue(double v, double scale);
// A JSON value as one CSV field (numbers at 10 digits, null empty, text
// quoted by csv::Field).
std::string Field(const nlohmann::json& j);
// The number, or null when it is not finite.
nlohmann::json Finite(double v);

}  // namespace geoloc::harness::study
