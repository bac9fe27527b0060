#include "geoloc/harness/study/budget.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "geoloc/harness/io/csv_table.h"

namespace geoloc::harness {
namespace {

using nlohmann::json;

// The shortest text that reads back to the same double.
std::string Exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double ValueOf(const scenes::SensorSpec& s, const std::string& key) {
  if (key == "sensors.sigma_horizontal_m") return s.sigma_horizontal_m;
  if (key == "sensors.sigma_baro_m") return s.sigma_baro_m;
  if (key == "sensors.sigma_yaw_deg") return s.sigma_yaw_deg;
  if (key == "sensors.sigma_pitch_deg") return s.sigma_pitch_deg;
  if (key == "sensors.sigma_roll_deg") return s.sigma_roll_deg;
  if (key == "sensors.yaw_bias_deg") return s.yaw_bias_deg;
  if (key == "sensors.sigma_px") return s.sigma_px;
  return 1.0;  // the rendered detection noise: always there
}

// The quantities of the budget, and their names in the tables.
const std::vector<std::pair<std::string, std::string>>& BudgetQuantities() {
  static const std::vector<std::pair<std::string, std::string>> q = {
      {"horizontal_m", "target horizontal, m"},
      {"up_m", "target up, m"},
      {"yaw_bias_deg", "δψ, deg"},
      {"h_m", "h, m"}};
  return q;
}

double Get(const json& q, const char* stat) {
  return q.contains(stat) && q[stat].is_number() ? q[stat].get<double>() : 0.0;
}

// A budget quantity of one method at one point: its mean square, variance
// (over the runs, n - 1) and mean. The horizontal error's are the sums of
// the north and east components' (the trace of its 2 x 2 covariance).
struct Moments {
  bool present = false;
  double mean_square = 0.0, variance = 0.0, mean = 0.0;
  json crlb_sigma;
  std::string unit;
};

Moments MomentsOf(const json& record, const std::string& method, const std::string& q) {
  Moments m;
  if (!record["figures"].contains(method)) return m;
  const json& qs = record["figures"][method]["quantities"];
  const auto add = [&m](const json& x) {
    m.mean_square += Get(x, "rms") * Get(x, "rms");
    m.variance += Get(x, "std") * Get(x, "std");
  };
  if (q == "horizontal_m") {
    if (!qs.contains("north_m")) return m;
    add(qs["north_m"]);
    add(qs["east_m"]);
    m.mean = Get(qs["horizontal_m"], "mean");
    m.crlb_sigma = qs["horizontal_m"]["crlb_sigma"];
    m.unit = "m";
  } else {
    if (!qs.contains(q)) return m;
    add(qs[q]);
    m.mean = Get(qs[q], "mean");
    m.crlb_sigma = qs[q]["crlb_sigma"];
    m.unit = qs[q]["unit"].get<std::string>();
  }
  m.present = true;
  return m;
}

// printf pads by bytes: pad by UTF-8 code points.
std::string Pad(const std::string& text, size_t width) {
  size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;
  return text + std::string(chars < width ? width - chars : 0, ' ');
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%9.4g", v);
  return buf;
}

std::string Percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%6.1f%%", 100.0 * v);
  return buf;
}

double Variance(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return ss / static_cast<double>(x.size() - 1);
}

// The variance of all together over the variance of the run-by-run sum of
// the single sources' errors (the points draw the same noise in run i), and
// the runs it used: every run in which the method succeeded at every point.
// In the linear regime the error of all together is that sum, run by run,
// so this ratio is 1 but for the nonlinearity; the plain ratio of variances
// adds the sampling covariances of independent sources, O(1/sqrt(runs)).
std::pair<json, int> PairedRatio(const StudyResult& r, const json& all, const std::string& method,
                                 const std::string& q) {
  const std::vector<std::string> components = q == "horizontal_m"
                                                  ? std::vector<std::string>{"north_m", "east_m"}
                                                  : std::vector<std::string>{q};
  // run index -> per component (sum of the sources, all together)
  std::map<std::uint64_t, std::vector<std::pair<double, double>>> runs;
  std::map<std::uint64_t, int> seen;
  int sources = 0;
  for (const PointResult& p : r.results) {
    const bool is_all = &p.record == &all;
    const json& re = p.record["run_errors"];
    if (!re.is_object() || !re.contains(method)) return {json(), 0};
    if (!is_all) ++sources;
    const json& m = re[method];
    for (size_t k = 0; k < m["run"].size(); ++k) {
      const std::uint64_t run = m["run"][k].get<std::uint64_t>();
      bool ok = true;
      for (const std::string& c : components) ok = ok && m[c][k].is_number();
      if (!ok) continue;
      auto& v = runs[run];
      v.resize(components.size(), {0.0, 0.0});
      for (size_t c = 0; c < components.size(); ++c) {
        (is_all ? v[c].second : v[c].first) += m[components[c]][k].get<double>();
      }
      ++seen[run];
    }
  }
  std::vector<std::vector<double>> sum(components.size()), together(components.size());
  for (const auto& [run, v] : runs) {
    if (seen[run] != sources + 1) continue;  // the method failed at some point
    for (size_t c = 0; c < components.size(); ++c) {
      sum[c].push_back(v[c].first);
      together[c].push_back(v[c].second);
    }
  }
  double num = 0.0, den = 0.0;
  for (size_t c = 0; c < components.size(); ++c) {
    num += Variance(together[c]);
    den += Variance(sum[c]);
  }
  const int n = static_cast<int>(sum.front().size());
  return {den > 0.0 ? json(num / den) : json(), n};
}

const json* AllPoint(const StudyResult& r) {
  for (const PointResult& p : r.results) {
    if (p.record["label"] == "all") return &p.record;
  }
  return nullptr;
}

}  // namespace

std::vector<NoiseSource> NoiseSources(SourceMode mode) {
  std::vector<NoiseSource> s = {
      {"gps_horizontal", "sensors.sigma_horizontal_m", "GPS north and east noise"},
      {"baro", "sensors.sigma_baro_m", "barometric altitude noise"},
      {"ahrs_yaw", "sensors.sigma_yaw_deg", "AHRS yaw noise"},
      {"ahrs_pitch", "sensors.sigma_pitch_deg", "AHRS pitch noise"},
      {"ahrs_roll", "sensors.sigma_roll_deg", "AHRS roll noise"},
      {"yaw_bias", "sensors.yaw_bias_deg", "AHRS yaw bias"},
  };
  if (mode == SourceMode::kRendered) {
    s.push_back({"detection", "", "detection error of the rendered frames"});
  } else {
    s.push_back({"pixel", "sensors.sigma_px", "pixel noise"});
  }
  return s;
}

std::vector<StudyPoint> BudgetPoints(const scenes::Scenario& scenario, SourceMode mode) {
  // The estimators assume the scenario's whole noise model at every point.
  const scenes::SensorSpec assumed = scenario.estimator.noise_model.Applied(scenario.sensors);
  std::vector<std::string> pinned;
  for (const char* key : {"sigma_horizontal_m", "sigma_baro_m", "sigma_yaw_deg", "sigma_pitch_deg",
                          "sigma_roll_deg", "sigma_px"}) {
    pinned.push_back(std::string("estimator.noise_model.") + key + "=" +
                     Exact(ValueOf(assumed, std::string("sensors.") + key)));
  }
  const std::vector<NoiseSource> sources = NoiseSources(mode);
  std::vector<StudyPoint> points;
  for (const NoiseSource& on : sources) {
    if (ValueOf(scenario.sensors, on.key) == 0.0) continue;
    StudyPoint p;
    p.label = on.name;
    p.mode = on.key.empty() ? SourceMode::kRendered : SourceMode::kSynthetic;
    p.overrides = pinned;
    for (const NoiseSource& off : NoiseSources(SourceMode::kSynthetic)) {
      if (off.key != on.key) p.overrides.push_back(off.key + "=0");
    }
    points.push_back(p);
  }
  StudyPoint all;
  all.label = "all";
  all.mode = mode;
  all.overrides = pinned;
  points.push_back(all);
  return points;
}

std::vector<std::string> AbsentSources(const scenes::Scenario& scenario, SourceMode mode) {
  std::vector<std::string> absent;
  for (const NoiseSource& s : NoiseSources(mode)) {
    if (ValueOf(scenario.sensors, s.key) == 0.0) absent.push_back(s.name);
  }
  return absent;
}

json BudgetJson(const StudyResult& r, const std::vector<std::string>& absent) {
  json b;
  json sources = json::array();
  for (const PointResult& p : r.results) {
    if (p.record["label"] != "all") sources.push_back(p.record["label"]);
  }
  b["sources"] = sources;
  b["absent"] = absent;
  b["methods"] = json::object();
  b["method_order"] = json::array();
  const json* all = AllPoint(r);
  if (!all) return b;
  b["method_order"] = (*all)["methods"];
  for (const json& name : (*all)["methods"]) {
    const std::string method = name.get<std::string>();
    json mj = json::object();
    for (const auto& [q, title] : BudgetQuantities()) {
      const Moments a = MomentsOf(*all, method, q);
      if (!a.present) continue;
      json per = json::object();
      double sum_var = 0.0, sum_ms = 0.0;
      for (const PointResult& p : r.results) {
        if (&p.record == all) continue;
        const Moments m = MomentsOf(p.record, method, q);
        per[p.record["label"].get<std::string>()] = {
            {"mean_square", m.mean_square}, {"variance", m.variance}, {"mean", m.mean}};
        sum_var += m.variance;
        sum_ms += m.mean_square;
      }
      const std::pair<json, int> paired = PairedRatio(r, *all, method, q);
      mj[q] = {
          {"unit", a.unit},
          {"sources", per},
          {"all", {{"mean_square", a.mean_square}, {"variance", a.variance}, {"mean", a.mean}}},
          {"sum_of_sources", {{"mean_square", sum_ms}, {"variance", sum_var}}},
          {"variance_ratio", sum_var > 0.0 ? json(a.variance / sum_var) : json()},
          {"mean_square_ratio", sum_ms > 0.0 ? json(a.mean_square / sum_ms) : json()},
          {"paired_variance_ratio", paired.first},
          {"paired_runs", paired.second},
          {"crlb_sigma", a.crlb_sigma}};
    }
    b["methods"][method] = mj;
  }
  return b;
}

std::string BudgetCsv(const StudyResult& r) {
  const json budget = BudgetJson(r, {});
  std::ostringstream os;
  os << "source,mode,method,quantity,unit,succeeded,capped,failed,count,rms,mean,std,mean_square,"
        "variance,variance_share,crlb_sigma,paired_variance_ratio\n";
  const auto rows = [&](const std::string& label, const std::string& mode, const json* record) {
    for (const json& name : budget["method_order"]) {
      const std::string method = name.get<std::string>();
      for (const auto& [q, title] : BudgetQuantities()) {
        if (!budget["methods"][method].contains(q)) continue;
        const json& b = budget["methods"][method][q];
        const double sum = b["sum_of_sources"]["variance"].get<double>();
        os << CsvField(label) << ',' << csv::Field(mode) << ',' << csv::Field(method) << ',' << q
           << ',' << b["unit"].get<std::string>() << ',';
        if (!record) {  // the sum of the single sources
          os << ",,,," << CsvField(std::sqrt(b["sum_of_sources"]["mean_square"].get<double>()))
             << ",,," << CsvField(b["sum_of_sources"]["mean_square"]) << ','
             << CsvField(b["sum_of_sources"]["variance"]) << ",1,,\n";
          continue;
        }
        const json& m = (*record)["figures"][method];
        const Moments x = MomentsOf(*record, method, q);
        os << CsvField(m["succeeded"]) << ',' << CsvField(m["capped"]) << ','
           << CsvField(m["failed"]) << ','
           << CsvField(m["quantities"][q == "horizontal_m" ? "north_m" : q]["count"]) << ','
           << CsvField(std::sqrt(x.mean_square)) << ',' << CsvField(x.mean) << ','
           << CsvField(std::sqrt(x.variance)) << ',' << CsvField(x.mean_square) << ','
           << CsvField(x.variance) << ',' << (sum > 0.0 ? CsvField(x.variance / sum) : "") << ','
           << CsvField(x.crlb_sigma) << ','
           << (label == "all" ? CsvField(b["paired_variance_ratio"]) : "") << '\n';
      }
    }
  };
  for (const PointResult& p : r.results) {
    rows(p.record["label"].get<std::string>(), p.record["mode"].get<std::string>(), &p.record);
  }
  rows("sum_of_sources", "", nullptr);
  return os.str();
}

std::string BudgetTable(const StudyResult& r, const std::vector<std::string>& absent) {
  const json budget = BudgetJson(r, absent);
  std::ostringstream os;
  os << "Error budget (" << r.options.runs << " runs a point, seed " << r.options.seed
     << "): each noise source alone, then all together; the estimators assume the scenario's "
        "whole noise model at every point.\n"
        "rms: root mean square error; σ: its spread over the runs; share: σ² over the sum of the "
        "single sources' σ²\n(for all together: its σ² over that sum, 100% when the sources add "
        "up);\npaired: σ² of all together over the σ² of the run-by-run sum of the single "
        "sources' errors\n(the points draw the same noise in run i: 100% but for the "
        "nonlinearity, free of the sampling noise of the plain ratio).\n";
  for (const json& name : budget["method_order"]) {
    const std::string method = name.get<std::string>();
    const json& qs = budget["methods"][method];
    std::vector<std::string> shown;
    os << "\n" << method << "\n  | " << Pad("source", 16);
    for (const auto& [q, title] : BudgetQuantities()) {
      if (!qs.contains(q)) continue;
      shown.push_back(q);
      os << " | " << Pad(title, 27);
    }
    os << " |\n  | " << Pad("", 16);
    for (size_t i = 0; i < shown.size(); ++i)
      os << " | "
         << "      rms         σ   share";
    os << " |\n  |" << std::string(18, '-');
    for (size_t i = 0; i < shown.size(); ++i) os << "|" << std::string(29, '-');
    os << "|\n";
    const auto cell = [](const json& m, double sum) {
      const double var = m["variance"].get<double>();
      return Num(std::sqrt(m["mean_square"].get<double>())) + " " + Num(std::sqrt(var)) + " " +
             (sum > 0.0 ? Percent(var / sum) : std::string("      -"));
    };
    for (const json& label : budget["sources"]) {
      os << "  | " << Pad(label.get<std::string>(), 16);
      for (const std::string& q : shown) {
        os << " | "
           << cell(qs[q]["sources"][label.get<std::string>()],
                   qs[q]["sum_of_sources"]["variance"].get<double>());
      }
      os << " |\n";
    }
    os << "  | " << Pad("sum of sources", 16);
    for (const std::string& q : shown) {
      const json& s = qs[q]["sum_of_sources"];
      os << " | " << Num(std::sqrt(s["mean_square"].get<double>())) << " "
         << Num(std::sqrt(s["variance"].get<double>())) << "    100%";
    }
    os << " |\n  | " << Pad("all together", 16);
    for (const std::string& q : shown) {
      os << " | " << cell(qs[q]["all"], qs[q]["sum_of_sources"]["variance"].get<double>());
    }
    os << " |\n  | " << Pad("paired", 16);
    for (const std::string& q : shown) {
      const json& p = qs[q]["paired_variance_ratio"];
      os << " | " << Pad("", 20) << (p.is_number() ? Percent(p.get<double>()) : Pad("      -", 7));
    }
    os << " |\n  | " << Pad("CRLB σ", 16);
    for (const std::string& q : shown) {
      const json& c = qs[q]["crlb_sigma"];
      os << " | " << Pad("", 10) << (c.is_number() ? Num(c.get<double>()) : Pad("        -", 9))
         << Pad("", 8);
    }
    os << " |\n";
  }
  if (!absent.empty()) {
    os << "\nnot in the scenario (its value is 0):";
    for (const std::string& a : absent) os << " " << a;
    os << "\n";
  }
  return os.str();
}

}  // namespace geoloc::harness
