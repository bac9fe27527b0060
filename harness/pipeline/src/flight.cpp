#include "geoloc/harness/pipeline/flight.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "geoloc/harness/imaging/run_report_html.h"
#include "geoloc/harness/outputs/geo_exports.h"

namespace geoloc::harness {
namespace {

// The observations of every frame, with report.html's snapshots (a few
// frames cropped around the tags as they go by).
Observations Collect(const FlightJob& job, FrameSnapshotCollector& snapshots) {
  const int total = job.source->frame_count();
  const auto on_frame = [&](const FrameObservation& f) {
    if (job.on_frame) job.on_frame(f);
    if (job.frame_image) {
      if (const renderer::ImageU8* image = job.frame_image()) snapshots.Offer(f, *image);
    }
    if (job.progress) job.progress(f.frame_index + 1, total);
  };
  Observations obs = job.shot_frame ? CollectObservations(job.scenario->camera.intrinsics,
                                                          *job.shot_frame, *job.source, on_frame)
                                    : CollectObservations(*job.scenario, *job.source, on_frame);
  if (job.truth_known) obs.truth_known = *job.truth_known;
  return obs;
}

// One line a method: its failure, or its calibration and target against
// truth (or the target's position, with print_positions).
void PrintMethods(const RunResult& result, bool print_positions, bool truth_points) {
  for (const MethodResult& m : result.methods) {
    if (!m.ok) {
      std::cout << "  " << m.name << ": FAILED (" << m.reason << "): " << m.message << "\n";
      continue;
    }
    std::printf("  %-12s", m.name.c_str());
    if (print_positions) {
      if (m.calibrates) std::printf(" yaw bias %7.2f deg, h %7.2f m,", m.yaw_bias_deg, m.h_m);
      const Eigen::Vector3d& p = m.target_in_nav;
      std::printf(" target N %8.2f E %8.2f D %7.2f m", p.x(), p.y(), p.z());
      if (truth_points) {
        std::printf(" (err N %6.2f E %6.2f U %5.2f)", m.target_error_ned_m.x(),
                    m.target_error_ned_m.y(), 0.0 - m.target_error_ned_m.z());
      }
      std::printf("\n");
      continue;
    }
    if (m.calibrates) {
      std::printf(" yaw bias %7.2f deg (err %6.2f), h %7.2f m (err %5.2f),", m.yaw_bias_deg,
                  m.yaw_bias_error_deg, m.h_m, m.h_error_m);
    }
    std::printf(" target err N %6.2f E %6.2f U %5.2f m\n", m.target_error_ned_m.x(),
                m.target_error_ned_m.y(), 0.0 - m.target_error_ned_m.z());
  }
}

// The success rule: some method calibrated and located the target. "" when
// one did; else why none did, with the first failed method's message.
std::string FailureOf(const RunResult& result, const std::string& no_goi_message) {
  for (const MethodResult& m : result.methods) {
    if (m.ok && m.calibrates) return "";
  }
  if (result.goi_bearings == 0 && !no_goi_message.empty()) return no_goi_message;
  std::string failure = "no method calibrated and located the target";
  for (const MethodResult& m : result.methods) {
    if (!m.ok) return failure + "; " + m.name + ": " + m.message;
  }
  return failure;
}

// Evaluates and prints each expectation with its measured value.
std::vector<ExpectationOutcome> Evaluate(const std::vector<Expectation>& expectations,
                                         const RunResult& result) {
  std::vector<ExpectationOutcome> outcomes;
  for (const Expectation& x : expectations) {
    outcomes.push_back(EvaluateExpectation(x, result));
    std::cout << "  expect " << FormatOutcome(outcomes.back()) << "\n";
  }
  return outcomes;
}

// Every output into the staging directory; estimate.json and the map
// exports only for a run that located the target, so nothing reading them
// mistakes a failure for a fix.
void WriteOutputs(const FlightJob& job, const Observations& obs, const RunResult& result,
                  const std::string& failure, const std::vector<FrameSnapshot>& snapshots) {
  nlohmann::json extra = nlohmann::json::object();
  if (failure.empty() && job.extra_estimate_json) {
    if (nlohmann::json j = job.extra_estimate_json(obs, result); !j.is_null()) extra = j;
  }
  const scenes::Scenario& s = *job.scenario;
  RunOutputs outputs =
      FormatRunOutputs(s, obs, result, SourceModeName(job.mode), failure, job.provenance, extra);
  outputs.report_html = RunReportHtml(s, obs, result, job.mode, failure, job.provenance,
                                      job.scenario_text, snapshots);
  const std::string& dir = job.claims->staged->staging();
  WriteRunOutputs(dir, outputs);
  if (failure.empty()) WriteGeoExports(dir, FormatGeoExports(s, obs, result, job.provenance));
}

// The closing lines and the flight's status.
FlightResult Conclude(const FlightJob& job, const std::string& failure, bool expectations_met) {
  if (!failure.empty()) {
    std::cerr << job.command << ": " << failure << "\nwrote " << job.out_dir
              << "/{detections.csv,measurements.csv,targets.csv,report.md,report.html"
              << job.extra_outputs << "} marked FAILED (no estimate.json)\n";
    return {FlightStatus::kEstimationFailed, failure};
  }
  std::cout << "wrote " << job.out_dir
            << "/{detections.csv,measurements.csv,targets.csv,estimate.json,estimate.geojson,"
               "estimate.kml,target.cot.xml,report.md,report.html"
            << job.extra_outputs << "}"
            << (job.claims->junit ? " and " + job.junit_path : std::string()) << "\n";
  if (!expectations_met) {
    std::cerr << job.command << ": an expectation failed (see above)\n";
    return {FlightStatus::kExpectationFailed, "an expectation failed"};
  }
  return {};
}

}  // namespace

FlightClaims ClaimFlightOutputs(const std::string& out_dir, const std::string& junit_path,
                                const std::vector<std::string>& inputs) {
  RefuseDirectoryHoldingInputs(out_dir, inputs, "--out");
  FlightClaims claims;
  if (!junit_path.empty()) {
    RefuseOverwritingInputs(junit_path, inputs, "--junit");
    if (PathWithin(junit_path, out_dir)) {
      throw OutputPathError("--junit " + junit_path + " is inside --out " + out_dir +
                            ", which the run replaces as a whole; write it elsewhere");
    }
    claims.junit.emplace(junit_path, "--junit");
  }
  claims.staged = std::make_unique<StagedDirectory>(out_dir, "report.md", "--out");
  return claims;
}

std::vector<Expectation> ParseExpectations(const std::vector<std::string>& texts,
                                           const std::string& command) {
  std::vector<Expectation> out;
  for (const std::string& text : texts) {
    out.push_back(ParseExpectation(text, scenes::EstimatorSpec::AllMethods()));
    if (const std::string note = SignedBoundNote(out.back()); !note.empty()) {
      std::cerr << command << ": note: " << note << "\n";
    }
  }
  return out;
}

std::string FlightJob::Check() const {
  if (!scenario) return "FlightJob.scenario is not set";
  if (!source) return "FlightJob.source is not set";
  if (!claims || !claims->staged) return "FlightJob.claims holds no --out (ClaimFlightOutputs)";
  if (mode == SourceMode::kAuto) return "FlightJob.mode must be resolved (ResolveSourceMode)";
  return "";
}

FlightResult RunFlight(const FlightJob& job) {
  if (const std::string problem = job.Check(); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  FrameSnapshotCollector snapshots;
  const auto start = std::chrono::steady_clock::now();
  const Observations obs = Collect(job, snapshots);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RunResult result = EstimateAndScore(*job.scenario, obs, 0);
  ScoreTargets(*job.scenario, obs, result);
  if (job.print_summary) job.print_summary(obs, result, seconds);
  PrintMethods(result, job.print_positions, obs.truth_known.points);
  const std::string failure = FailureOf(result, job.no_goi_message);
  const std::vector<ExpectationOutcome> outcomes = Evaluate(job.expectations, result);
  bool expectations_met = true;
  for (const ExpectationOutcome& o : outcomes) expectations_met = expectations_met && o.passed;
  WriteOutputs(job, obs, result, failure, snapshots.Pick());
  job.claims->staged->Publish();
  if (job.after_publish) job.after_publish();
  if (job.claims->junit) {
    job.claims->junit->Commit(JUnitReport(outcomes, job.junit_properties, job.command));
  }
  return Conclude(job, failure, expectations_met);
}

}  // namespace geoloc::harness
