// A study's outputs: sweep.json / budget.json with provenance, the tidy
// CSV and the text table (docs/outputs.md).
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/harness/io/csv_table.h"
#include "geoloc/harness/io/journal_checksum.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"
#include "study_text.h"

namespace geoloc::harness {

using nlohmann::json;
using study::Field;

std::string CsvField(const nlohmann::json& value) { return Field(value); }

const std::vector<std::pair<std::string, std::string>>& StudyQuantities() {
  static const std::vector<std::pair<std::string, std::string>> q = {
      {"north_m", "m"},      {"east_m", "m"}, {"up_m", "m"},
      {"horizontal_m", "m"}, {"h_m", "m"},    {"yaw_bias_deg", "deg"}};
  return q;
}

json StudyJson(const StudyResult& r, const StudyProvenance& provenance) {
  json j;
  j["geoloc_study"] = 1;
  j["command"] = r.command;
  j["version"] = provenance.version;
  j["source_revision"] = provenance.source_revision;
  std::string resolved;
  try {
    resolved = scenes::OverriddenScenarioText(r.scenario_text, r.scenario_path, r.overrides);
  } catch (const scenes::InputError& e) {
    resolved = "";
  }
  json name = json(), maneuver = json();
  if (!r.results.empty()) {
    name = r.results.front().record["monte_carlo"]["scenario"];
    maneuver = r.results.front().record["monte_carlo"]["maneuver"];
  }
  j["scenario"] = {{"source", r.scenario_path}, {"name", name},
                   {"maneuver", maneuver},      {"crc32", Crc32Hex(r.scenario_text)},
                   {"text", r.scenario_text},   {"overrides", r.overrides},
                   {"resolved", resolved}};
  j["runs"] = r.options.runs;
  j["seed"] = r.options.seed;
  j["common_random_numbers"] =
      "run i of every point draws its noise from (seed, i): the same draws at every point, "
      "scaled by that point's sigmas";
  json axes = json::array();
  for (const SweepAxis& a : r.axes) axes.push_back({{"keys", a.keys}, {"values", a.values}});
  j["axes"] = axes;
  json points = json::array();
  for (const PointResult& p : r.results) {
    points.push_back(p.record);
    points.back().erase("run_errors");
  }
  j["points"] = points;
  json exec_points = json::array();
  double busy = 0.0;
  for (const PointResult& p : r.results) {
    exec_points.push_back({{"index", p.record["index"]},
                           {"reused", p.reused},
                           {"seconds", p.seconds},
                           {"runs_computed", p.runs_computed},
                           {"runs_resumed", p.runs_resumed}});
    busy += p.seconds;
  }
  j["execution"] = {{"command_line", provenance.command_line},
                    {"threads", r.options.threads},
                    {"seconds", r.seconds},
                    {"runs_computed", r.runs_computed},
                    {"runs_resumed", r.runs_resumed},
                    {"points_reused", r.points_reused},
                    {"runs_per_second", busy > 0.0 ? json(r.runs_computed / busy) : json()},
                    {"points", exec_points}};
  return j;
}

std::string StudyCsv(const StudyResult& r) {
  std::ostringstream os;
  os << "point";
  std::vector<std::string> keys;
  for (const SweepAxis& a : r.axes) {
    for (const std::string& k : a.keys) keys.push_back(k);
  }
  for (const std::string& k : keys) os << ',' << csv::Field(k);
  os << ",mode,method,quantity,unit,succeeded,capped,failed,count,rms,rms_se,mean,std,max,"
        "crlb_sigma\n";
  for (const PointResult& pr : r.results) {
    const json& rec = pr.record;
    std::string prefix = Field(rec["index"]);
    const size_t index = rec["index"].get<size_t>();
    const StudyPoint& point = r.points.at(index);
    size_t axis = 0;
    for (const SweepAxis& a : r.axes) {
      for (size_t k = 0; k < a.keys.size(); ++k) prefix += "," + csv::Field(point.values.at(axis));
      ++axis;
    }
    prefix += "," + Field(rec["mode"]);
    for (const json& name : rec["methods"]) {
      const json& m = rec["figures"][name.get<std::string>()];
      for (const auto& [q, unit] : StudyQuantities()) {
        if (!m["quantities"].contains(q)) continue;
        const json& f = m["quantities"][q];
        os << prefix << ',' << Field(name) << ',' << q << ',' << unit << ','
           << Field(m["succeeded"]) << ',' << Field(m["capped"]) << ',' << Field(m["failed"]) << ','
           << Field(f["count"]) << ',' << Field(f["rms"]) << ',' << Field(f["rms_se"]) << ','
           << Field(f["mean"]) << ',' << Field(f["std"]) << ',' << Field(f["max"]) << ','
           << Field(f["crlb_sigma"]) << '\n';
      }
    }
    const json& d = rec["detection"];
    if (d.is_object()) {
      const std::string det = prefix + ",detector,";
      const int goi = d["goi_in_view"].get<int>(), target = d["target_in_view"].get<int>();
      for (const auto& [rate, in_view] :
           {std::pair<const char*, int>{"detection_rate", goi + target},
            {"goi_detection_rate", goi},
            {"target_detection_rate", target}}) {
        os << det << rate << ",1,,,," << in_view << ",,," << Field(d[rate]) << ",,,\n";
      }
      const json& e = d["error_px"];
      os << det << "error_px,px,,,," << Field(e["count"]) << ',' << Field(e["rms"]) << ",,"
         << Field(e["mean"]) << ',' << Field(e["std"]) << ',' << Field(e["max"]) << ",\n";
      os << det << "error_max_px,px,,,," << Field(e["count"]) << ",,,,," << Field(d["error_max_px"])
         << ",\n";
    }
  }
  return os.str();
}

std::string StudyTable(const StudyResult& r) {
  std::ostringstream os;
  std::vector<std::string> keys;
  for (const SweepAxis& a : r.axes) keys.push_back(a.Name());
  const auto cell = [](const json& q, const char* stat) -> std::string {
    if (!q.is_object() || q[stat].is_null()) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", q[stat].get<double>());
    return buf;
  };
  os << "  point";
  for (const std::string& k : keys) os << " | " << k;
  if (keys.empty()) os << " | source";
  os << " | method | ok | horizontal rms m | up rms m | yaw bias rms deg (CRLB) | h rms m (CRLB)\n";
  for (const PointResult& pr : r.results) {
    const json& rec = pr.record;
    const StudyPoint& point = r.points.at(rec["index"].get<size_t>());
    for (const json& name : rec["methods"]) {
      const json& m = rec["figures"][name.get<std::string>()];
      const json& q = m["quantities"];
      os << "  " << rec["index"].get<size_t>();
      for (const std::string& v : point.values) os << " | " << v;
      if (keys.empty()) os << " | " << point.label;
      os << " | " << name.get<std::string>() << " | " << m["succeeded"].get<int>() << " | "
         << cell(q["horizontal_m"], "rms") << " | "
         << (q.contains("up_m") ? cell(q["up_m"], "rms") : "-") << " | ";
      if (q.contains("yaw_bias_deg")) {
        os << cell(q["yaw_bias_deg"], "rms") << " (" << cell(q["yaw_bias_deg"], "crlb_sigma")
           << ") | " << cell(q["h_m"], "rms") << " (" << cell(q["h_m"], "crlb_sigma") << ")";
      } else {
        os << "- | -";
      }
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace geoloc::harness
