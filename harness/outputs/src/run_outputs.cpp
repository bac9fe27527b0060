#include "geoloc/harness/outputs/run_outputs.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/io/csv_table.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/scenes/geodetic.h"

namespace geoloc::harness {

using scenes::Wgs84;
namespace {

using geometry::RadToDeg;

// `truth_pixels`: false for recorded frames, whose true camera pose is not
// known: in_view, the truth pixel and the error are left empty.
void Sighting(std::ostream& os, const FrameObservation& f, const char* object,
              const PointSighting& s, bool truth_pixels) {
  os << f.frame_index << ',' << f.time_s << ',' << csv::Field(object) << ',';
  if (truth_pixels) os << s.in_view;
  os << ',' << s.detected << ',' << csv::Field(s.failure) << ',';
  if (s.in_view && truth_pixels) {
    os << s.truth_px.x() << ',' << s.truth_px.y();
  } else {
    os << ',';
  }
  os << ',';
  if (s.detected) {
    os << s.measured_px.x() << ',' << s.measured_px.y() << ',';
    if (s.in_view && truth_pixels) os << (s.measured_px - s.truth_px).norm();
  } else {
    os << ",,";
  }
  os << '\n';
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// One method's per-frame fixes of a target (targets.csv's lines), which
// estimate.json and report.md both summarise.
struct FrameFixSummary {
  std::string method;
  int fixes = 0, failed = 0;
  double sum_sq_horizontal_m2 = 0.0;
  double HorizontalRmsM() const { return std::sqrt(sum_sq_horizontal_m2 / fixes); }
};

// Per method, in the order the methods first appear.
std::vector<FrameFixSummary> SummarizeFrameFixes(const TargetResult& t) {
  std::vector<FrameFixSummary> out;
  for (const TargetFrameResult& f : t.frames) {
    for (const TargetFrameFix& x : f.fixes) {
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const FrameFixSummary& m) { return m.method == x.method; });
      if (it == out.end()) it = out.insert(out.end(), FrameFixSummary{x.method});
      if (x.ok) {
        ++it->fixes;
        it->sum_sq_horizontal_m2 += x.error_ned_m.head<2>().squaredNorm();
      } else {
        ++it->failed;
      }
    }
  }
  return out;
}

// detections.csv: one line per frame and object (the GOI, the target, the
// other targets by name), in frame order.
std::string DetectionsCsv(const scenes::Scenario& scenario, const Observations& obs) {
  std::ostringstream os;
  os << std::setprecision(10);
  os << "frame,time_s,object,in_view,detected,failure,truth_u_px,truth_v_px,detected_u_px,"
        "detected_v_px,error_px\n";
  for (const FrameObservation& f : obs.frames) {
    Sighting(os, f, "goi", f.goi, obs.truth_known.camera_pose);
    Sighting(os, f, "target", f.target, obs.truth_known.camera_pose);
    // The other targets by name (Scenario::Check keeps "goi" and "target" theirs).
    for (std::size_t j = 0; j < f.other_targets.size() && j < scenario.other_targets.size(); ++j) {
      Sighting(os, f, scenario.other_targets[j].name.c_str(), f.other_targets[j],
               obs.truth_known.camera_pose);
    }
  }
  return os.str();
}

// measurements.csv: one line per frame, the navigation the estimators were
// given and the measured GOI and target pixels (empty when not detected).
std::string MeasurementsCsv(const Observations& obs) {
  std::ostringstream os;
  os << std::setprecision(10);
  os << "frame,time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,goi_u_px,goi_v_px,"
        "target_u_px,target_v_px\n";
  for (const FrameObservation& f : obs.frames) {
    os << f.frame_index << ',' << f.time_s << ',' << f.nav.p_in_nav.x() << ',' << f.nav.p_in_nav.y()
       << ',' << f.nav.p_in_nav.z() << ',' << geometry::RadToDeg(f.nav.attitude.yaw_rad) << ','
       << geometry::RadToDeg(f.nav.attitude.pitch_rad) << ','
       << geometry::RadToDeg(f.nav.attitude.roll_rad);
    for (const PointSighting* s : {&f.goi, &f.target}) {
      if (s->detected) {
        os << ',' << s->measured_px.x() << ',' << s->measured_px.y();
      } else {
        os << ",,";
      }
    }
    os << '\n';
  }
  return os.str();
}

// targets.csv: one line per target, frame and method of the per-frame fixes;
// the truth and error columns only when the target truth is known. Empty
// when the run has no targets.
std::string TargetsCsv(const RunResult& result, const TruthKnown& known) {
  if (result.targets.empty()) return {};
  std::ostringstream os;
  os << std::setprecision(10);
  os << "target,role,frame,time_s,method,ok,reason,north_m,east_m,down_m";
  if (known.points) {
    os << ",truth_north_m,truth_east_m,truth_down_m,error_north_m,error_east_m,error_down_m,"
          "error_horizontal_m";
  }
  os << '\n';
  for (const TargetResult& t : result.targets) {
    for (const TargetFrameResult& f : t.frames) {
      for (const TargetFrameFix& x : f.fixes) {
        os << csv::Field(t.name) << ',' << scenes::TargetRoleName(t.role) << ',' << f.frame << ','
           << f.time_s << ',' << csv::Field(x.method) << ',' << x.ok << ',' << csv::Field(x.reason)
           << ',';
        if (x.ok) {
          os << x.p_in_nav.x() << ',' << x.p_in_nav.y() << ',' << x.p_in_nav.z();
        } else {
          os << ",,";
        }
        if (known.points) {
          os << ',' << f.truth_in_nav.x() << ',' << f.truth_in_nav.y() << ',' << f.truth_in_nav.z()
             << ',';
          if (x.ok) {
            os << x.error_ned_m.x() << ',' << x.error_ned_m.y() << ',' << x.error_ned_m.z() << ','
               << x.error_ned_m.head<2>().norm();
          } else {
            os << ",,,";
          }
        }
        os << '\n';
      }
    }
  }
  return os.str();
}

// estimate.json's entry of one method: its reason when it failed, else the
// target in NED and WGS84 and, for a calibrating method, δψ̂ and ĥ; errors
// only against the truth that is known.
nlohmann::json MethodJson(const scenes::Scenario& scenario, const TruthKnown& known,
                          const MethodResult& m) {
  nlohmann::json b;
  b["ok"] = m.ok;
  if (!m.ok) {
    b["reason"] = m.reason;
    b["message"] = m.message;
  } else {
    const Wgs84 w = Wgs84FromNed(scenario.geodetic_origin, m.target_in_nav);
    b["target_in_nav_m"] = Vec(m.target_in_nav);
    b["target_wgs84"] = {{"latitude_deg", w.latitude_deg},
                         {"longitude_deg", w.longitude_deg},
                         {"height_m", w.height_m},
                         {"height_datum", "WGS84 ellipsoid"}};
    if (known.points) b["target_error_ned_m"] = Vec(m.target_error_ned_m);
    b["capped"] = m.capped;
    if (m.calibrates) {
      b["yaw_bias_deg"] = m.yaw_bias_deg;
      b["h_m"] = m.h_m;
      if (known.yaw_bias) b["yaw_bias_error_deg"] = m.yaw_bias_error_deg;
      if (known.h) b["h_error_m"] = m.h_error_m;
    }
  }
  return b;
}

// estimate.json's entry of one target: its shot (a secondary's; the
// primary's is the top-level "methods") and the rms of its per-frame fixes
// (none for a decoy).
nlohmann::json TargetJson(const scenes::Scenario& scenario, const TruthKnown& known,
                          const TargetResult& t) {
  nlohmann::json b;
  b["role"] = scenes::TargetRoleName(t.role);
  b["moves"] = t.moves;
  if (t.frames_in_view >= 0) b["frames_in_view"] = t.frames_in_view;
  b["frames_detected"] = t.frames_detected;
  if (t.role == scenes::TargetRole::kSecondary) {
    b["shot_time_s"] = t.shot_time_s;
    for (const MethodResult& m : t.shot) b["methods"][m.name] = MethodJson(scenario, known, m);
    if (known.points) b["truth_at_shot_in_nav_m"] = Vec(t.truth_at_shot_in_nav);
  }
  if (t.role != scenes::TargetRole::kDecoy) {
    for (const FrameFixSummary& m : SummarizeFrameFixes(t)) {
      nlohmann::json x = {{"fixes", m.fixes}, {"failed", m.failed}};
      if (known.points && m.fixes > 0) x["horizontal_rms_m"] = m.HorizontalRmsM();
      b["per_frame"][m.method] = x;
    }
  }
  return b;
}

// estimate.json's "calibration": the paper's iterations, stereo pairs and
// WLS (Sec. III) with the δψ̂ and ĥ traces.
nlohmann::json CalibrationJson(const estimator::CalibrationResult& cal) {
  nlohmann::json c;
  c["iterations"] = cal.iterations;
  c["stereo_pairs"] = cal.altitude.pairs_used;
  c["stereo_pairs_rejected"] = cal.altitude.pairs_rejected;
  c["baseline_threshold_m"] = cal.altitude.baseline_threshold_m;
  c["wls_linearization"] = estimator::WlsLinearizationName(cal.wls.linearization);
  c["wls_iterations"] = cal.wls.iterations;
  c["bearings_rejected"] = cal.wls.bearings_rejected;
  std::vector<double> trace;
  for (double y : cal.yaw_bias_trace_rad) trace.push_back(geometry::RadToDeg(y));
  c["yaw_bias_trace_deg"] = trace;
  c["h_trace_m"] = cal.h_trace_m;
  return c;
}

// estimate.json: the run's provenance, the truth that is known, every
// method's and target's result and the paper's calibration (when it
// succeeded), then the keys of `extra`. Empty when the run failed
// (`failure` not empty).
std::string EstimateJson(const scenes::Scenario& scenario, const Observations& obs,
                         const RunResult& result, const std::string& mode,
                         const std::string& failure, const RunProvenance& provenance,
                         const nlohmann::json& extra) {
  if (!failure.empty()) return {};
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["source"] = scenario.source_path;
  j["mode"] = mode;
  j["frames"] = obs.frames_flown;
  j["goi_bearings"] = result.goi_bearings;
  j["target_bearings"] = result.target_bearings;
  j["target_shot_time_s"] = obs.target_shot_time_s;
  j["version"] = provenance.version;
  j["source_revision"] = provenance.source_revision;
  j["seed"] = provenance.seed;
  // Only what is known of the truth is written, and scored (a recorded
  // dataset may give none of it).
  const TruthKnown& known = obs.truth_known;
  // A climbing flight has no one true h (each method's is measured from its
  // own reference altitude, evaluation.h); its h errors are still written.
  const std::optional<double> level_h_m = LevelFlightTrueRelativeAltitudeM(scenario);
  nlohmann::json truth = nlohmann::json::object();
  // A moving target's truth is where it is at the shot frame.
  if (known.points) {
    truth["target_in_nav_m"] = Vec(scenario.target.PositionAt(obs.target_shot_time_s));
  }
  if (known.yaw_bias) truth["yaw_bias_deg"] = scenario.sensors.yaw_bias_deg;
  if (known.h && level_h_m) truth["h_m"] = *level_h_m;
  if (!truth.empty()) j["truth"] = truth;
  j["frame"] = "NED metres from geodetic_origin; h = z_p - z_v (paper sign, < 0 below the UAV)";
  for (const MethodResult& m : result.methods) {
    j["methods"][m.name] = MethodJson(scenario, known, m);
  }
  // Every target, the primary first.
  for (const TargetResult& t : result.targets)
    j["targets"][t.name] = TargetJson(scenario, known, t);
  if (const MethodResult* paper = result.Find("paper"); paper && paper->ok) {
    j["calibration"] = CalibrationJson(result.calibration);
  }
  for (const auto& [key, value] : extra.items()) j[key] = value;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// report.md's table of the methods: δψ̂, ĥ and the target's error (or, with
// no target truth, the estimate in NED from geodetic_origin), one row each.
void ReportMethodTable(std::ostream& md, const RunResult& result, const TruthKnown& known) {
  md << (known.points
             ? "| method | δψ̂, deg | ĥ, m | target north err, m | east err, m | up err, m |\n"
             : "| method | δψ̂, deg | ĥ, m | target north, m | east, m | down, m |\n")
     << "|---|---|---|---|---|---|\n";
  for (const MethodResult& m : result.methods) {
    md << "| " << m.name << " | ";
    if (!m.ok) {
      md << "failed: " << m.reason << " | | | | |\n";
      continue;
    }
    if (m.calibrates) {
      md << m.yaw_bias_deg << " | " << m.h_m << " | ";
    } else {
      md << "— | — | ";
    }
    // With no truth, the estimate itself (NED from geodetic_origin).
    const Eigen::Vector3d& e = known.points ? m.target_error_ned_m : m.target_in_nav;
    md << e.x() << " | " << e.y() << " | " << (known.points ? 0.0 - e.z() : e.z()) << " |\n";
  }
}

// report.md's table of the targets, one row each: the paper's shot error and
// the per-frame fixes' horizontal rms per method (targets.csv holds every
// fix). `md` is in fixed notation with 2 decimals.
void ReportTargetTable(std::ostream& md, const RunResult& result, const TruthKnown& known) {
  md << "\n| target | role | moves | frames in view | detected | shot: paper horiz. err, m | "
        "per-frame horiz. rms, m |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < result.targets.size(); ++i) {
    const TargetResult& t = result.targets[i];
    md << "| " << t.name << " | " << scenes::TargetRoleName(t.role) << " | "
       << (t.moves ? "yes" : "no") << " | "
       << (t.frames_in_view >= 0 ? std::to_string(t.frames_in_view) : std::string("—")) << " | "
       << t.frames_detected << " | ";
    const std::vector<MethodResult>& shot = i == 0 ? result.methods : t.shot;
    const MethodResult* paper = nullptr;
    for (const MethodResult& m : shot) paper = m.name == "paper" ? &m : paper;
    if (t.role == scenes::TargetRole::kDecoy) {
      md << "— (decoy) | — |\n";
      continue;
    }
    if (paper && paper->ok && known.points) {
      md << paper->target_error_ned_m.head<2>().norm();
    } else {
      md << (paper && !paper->ok ? "failed: " + paper->reason : std::string("—"));
    }
    md << " | ";
    std::string cells;
    for (const FrameFixSummary& m : SummarizeFrameFixes(t)) {
      if (m.fixes == 0 || !known.points) continue;
      std::ostringstream c;
      c << std::fixed << std::setprecision(2) << m.method << " " << m.HorizontalRmsM() << " ("
        << m.fixes << ")";
      cells += (cells.empty() ? "" : ", ") + c.str();
    }
    md << (cells.empty() ? "—" : cells) << " |\n";
  }
}

// report.md: the headline (FAILED and why when `failure` is set), the
// methods' table, the known truth, the targets' table for several or moving
// targets and the shared-plane note.
std::string ReportMd(const scenes::Scenario& scenario, const Observations& obs,
                     const RunResult& result, const std::string& mode, const std::string& failure) {
  const TruthKnown& known = obs.truth_known;
  const std::optional<double> level_h_m = LevelFlightTrueRelativeAltitudeM(scenario);
  std::ostringstream md;
  md << std::fixed << std::setprecision(2);
  md << (SourceModeFromName(mode) == SourceMode::kRecorded ? "# geoloc estimate: "
                                                           : "# geoloc run: ")
     << scenario.name << (failure.empty() ? "" : ": FAILED") << "\n\n";
  if (!failure.empty()) {
    md << "**FAILED: " << failure
       << ".** No estimate.json was written; detections.csv and measurements.csv hold what was "
          "observed. Each method's reason is in the table below.\n\n";
  }
  md << "Scenario `" << scenario.source_path << "`, " << mode << " frames: " << obs.frames_flown
     << " flown, GOI seen in " << result.goi_bearings << ", target in " << result.target_bearings
     << "; single shot at t = " << obs.target_shot_time_s << " s.\n\n";
  ReportMethodTable(md, result, known);
  std::ostringstream t;
  t << std::fixed << std::setprecision(2);
  if (known.yaw_bias) t << "δψ = " << scenario.sensors.yaw_bias_deg << " deg";
  if (known.h && level_h_m) t << (known.yaw_bias ? ", " : "") << "h = " << *level_h_m << " m";
  md << "\n";
  if (!t.str().empty()) md << "Truth: " << t.str() << ".\n";
  if (!known.points) {
    md << "No target truth: the table gives the estimates (NED metres from the origin), "
          "unscored.\n";
  }
  // Several or moving targets: one line each.
  if (result.targets.size() > 1 || (!result.targets.empty() && result.targets[0].moves)) {
    ReportTargetTable(md, result, known);
  }
  const std::string plane_note = SharedPlaneNote(scenario, obs);
  if (!plane_note.empty()) md << plane_note << "\n";
  return md.str();
}

}  // namespace

RunOutputs FormatRunOutputs(const scenes::Scenario& scenario, const Observations& obs,
                            const RunResult& result, const std::string& mode,
                            const std::string& failure, const RunProvenance& provenance,
                            const nlohmann::json& extra_estimate_json) {
  RunOutputs out;
  out.detections_csv = DetectionsCsv(scenario, obs);
  out.measurements_csv = MeasurementsCsv(obs);
  out.targets_csv = TargetsCsv(result, obs.truth_known);
  out.estimate_json =
      EstimateJson(scenario, obs, result, mode, failure, provenance, extra_estimate_json);
  out.report_md = ReportMd(scenario, obs, result, mode, failure);
  return out;
}

void WriteRunOutputs(const std::string& dir, const RunOutputs& o) {
  namespace fs = std::filesystem;
  const std::pair<const char*, const std::string*> files[] = {
      {"detections.csv", &o.detections_csv}, {"measurements.csv", &o.measurements_csv},
      {"targets.csv", &o.targets_csv},       {"estimate.json", &o.estimate_json},
      {"report.md", &o.report_md},           {"report.html", &o.report_html}};
  for (const auto& [name, content] : files) {
    if (content->empty()) continue;  // estimate.json of a failed run
    StagedFile((fs::path(dir) / name).string(), "--out").Commit(*content);
  }
}

}  // namespace geoloc::harness
