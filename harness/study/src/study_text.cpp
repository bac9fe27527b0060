#include "study_text.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "geoloc/harness/io/csv_table.h"

namespace geoloc::harness::study {

using nlohmann::json;

std::optional<double> Number(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

json Typed(const std::string& text) {
  if (const std::optional<double> v = Number(text)) {
    if (*v == std::floor(*v) && std::abs(*v) < 1e15 &&
        text.find_first_of(".eE") == std::string::npos) {
      return static_cast<long long>(*v);
    }
    return *v;
  }
  if (text == "true" || text == "false") return text == "true";
  return text;
}

std::vector<std::string> SplitTopLevel(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == sep && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(current);
  return parts;
}

std::string RangeValue(double v, double scale) {
  if (std::abs(v) < 1e-12 * scale) v = 0.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::string Field(const json& j) {
  if (j.is_null()) return "";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number_float()) {
    std::ostringstream os;
    os << std::setprecision(10) << j.get<double>();
    return os.str();
  }
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  return csv::Field(j.get<std::string>());
}

json Finite(double v) { return std::isfinite(v) ? json(v) : json(); }

}  // namespace geoloc::harness::study
