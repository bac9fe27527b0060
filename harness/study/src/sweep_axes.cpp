// The swept axes of a study and their grid (geoloc/harness/study/sweep.h).
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/input_file.h"
#include "study_text.h"

namespace geoloc::harness {

using study::Number;
using study::RangeValue;
using study::SplitTopLevel;
using util::Trim;

std::string SweepAxis::Name() const {
  std::string name;
  for (const std::string& k : keys) name += (name.empty() ? "" : "+") + k;
  return name;
}

SweepAxis ParseVary(const std::string& text) {
  const std::string where = "--vary " + text + ": ";
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw scenes::InputError(where +
                             "expected KEY=V1,V2,... or KEY=START:STOP:STEP, e.g. "
                             "sensors.sigma_px=0.5,1,2 or sensors.sigma_px=0:4:0.5");
  }
  SweepAxis axis;
  for (const std::string& k : SplitTopLevel(text.substr(0, eq), '+')) {
    const std::string key = Trim(k);
    if (key.empty()) {
      throw scenes::InputError(where +
                               "empty key before '='; name a scenario key such as "
                               "sensors.sigma_px (several joined by '+')");
    }
    if (std::find(axis.keys.begin(), axis.keys.end(), key) != axis.keys.end()) {
      throw scenes::InputError(where + "the key " + key + " is named twice");
    }
    axis.keys.push_back(key);
  }
  const std::string values = Trim(text.substr(eq + 1));
  if (values.empty()) {
    throw scenes::InputError(where + "no values after '='; give V1,V2,... or START:STOP:STEP");
  }
  const std::vector<std::string> items = SplitTopLevel(values, ',');
  const std::vector<std::string> range = SplitTopLevel(values, ':');
  const bool structured = values.front() == '[' || values.front() == '{' || values.front() == '"' ||
                          values.front() == '\'';
  if (items.size() == 1 && range.size() > 1 && !structured) {
    std::optional<double> n[3];
    if (range.size() == 3) {
      for (int i = 0; i < 3; ++i) n[i] = Number(range[i]);
    }
    if (range.size() != 3 || !n[0] || !n[1] || !n[2]) {
      throw scenes::InputError(where + "a range is START:STOP:STEP, three numbers (got '" + values +
                               "')");
    }
    const double start = *n[0], stop = *n[1], step = *n[2];
    if (step == 0.0 || (stop - start) / step < -1e-9) {
      throw scenes::InputError(where + "the STEP " + Trim(range[2]) +
                               " does not lead from START to STOP; give a step with the sign "
                               "of STOP - START (and not 0)");
    }
    const double steps = std::floor((stop - start) / step + 1e-9);
    if (!(steps + 1 <= kMaxStudyPoints)) {
      throw scenes::InputError(where + "the range has " + RangeValue(steps + 1, 1) +
                               " values, over the limit of " + std::to_string(kMaxStudyPoints) +
                               " points; use a larger step");
    }
    const double scale = std::max({std::abs(start), std::abs(stop), std::abs(step)});
    for (int i = 0; i <= static_cast<int>(steps); ++i) {
      axis.values.push_back(RangeValue(start + i * step, scale));
    }
  } else {
    for (const std::string& item : items) {
      const std::string v = Trim(item);
      if (v.empty()) {
        throw scenes::InputError(where +
                                 "an empty value in the list; separate values by single "
                                 "commas");
      }
      if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
        throw scenes::InputError(where + "the value " + v + " is listed twice");
      }
      axis.values.push_back(v);
    }
  }
  if (axis.values.size() > static_cast<size_t>(kMaxStudyPoints)) {
    throw scenes::InputError(where + std::to_string(axis.values.size()) +
                             " values, over the limit of " + std::to_string(kMaxStudyPoints));
  }
  return axis;
}

std::vector<StudyPoint> GridPoints(const std::vector<SweepAxis>& axes, SourceMode mode) {
  if (axes.empty()) throw scenes::InputError("--vary: give at least one KEY=VALUES to sweep");
  std::vector<std::string> keys;
  double count = 1;
  for (const SweepAxis& a : axes) {
    for (const std::string& k : a.keys) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) {
        throw scenes::InputError("--vary: the key " + k +
                                 " is swept by two --vary; give each key once (link keys "
                                 "that move together with '+': K1+K2=...)");
      }
      keys.push_back(k);
    }
    count *= static_cast<double>(a.values.size());
  }
  if (count > kMaxStudyPoints) {
    throw scenes::InputError("--vary: the grid has " + RangeValue(count, 1) +
                             " points, over the limit of " + std::to_string(kMaxStudyPoints) +
                             "; sweep fewer values");
  }
  std::vector<StudyPoint> points;
  std::vector<size_t> at(axes.size(), 0);
  for (int n = 0; n < static_cast<int>(count); ++n) {
    StudyPoint p;
    p.mode = mode;
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string& v = axes[a].values[at[a]];
      p.values.push_back(v);
      for (const std::string& k : axes[a].keys) p.overrides.push_back(k + "=" + v);
    }
    points.push_back(p);
    for (size_t a = axes.size(); a-- > 0;) {  // the last axis fastest
      if (++at[a] < axes[a].values.size()) break;
      at[a] = 0;
    }
  }
  return points;
}

}  // namespace geoloc::harness
