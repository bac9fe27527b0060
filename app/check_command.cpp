// `geoloc check`: can the images be trusted? The acceptance grid of viewing
// geometries (harness/tag_grid_check.h, docs/renderer.md): the AprilTag
// library's detections in Embree renders against the analytic tag pixels,
// and with --backends the OSMesa renders of the same noise-free views
// against the Embree ones. Exits 1 when a bound fails.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "data_files.h"
#include "exit_codes.h"
#include "geoloc/harness/imaging/tag_grid_check.h"
#include "geoloc/harness/io/atomic_file.h"
#include "imaging_commands.h"

namespace geoloc::app {
namespace {

struct CheckArgs {
  bool backends = false;
  bool verbose = false;
  std::string ground = DataFile("assets/ground_clutter.png");
  std::string json;
  int threads = 1;
};

nlohmann::json ToJson(const harness::TagGridSummary& s, bool backends) {
  nlohmann::json j = {{"cases", s.cases},
                      {"embree_detected", s.embree_detected},
                      {"centre_rms_px", s.centre_rms_px},
                      {"centre_max_px", s.centre_max_px},
                      {"corner_rms_px", s.corner_rms_px},
                      {"corner_max_px", s.corner_max_px},
                      {"failures", s.failures}};
  if (backends) {
    j["osmesa_detected"] = s.osmesa_detected;
    j["osmesa_centre_rms_px"] = s.osmesa_centre_rms_px;
    j["osmesa_centre_max_px"] = s.osmesa_centre_max_px;
    j["between_rms_px"] = s.between_rms_px;
    j["between_max_px"] = s.between_max_px;
    j["grey_diff_max"] = s.grey_diff_max;
  }
  return j;
}

int Run(const CheckArgs& a) {
  harness::TagCheckOptions options;
  options.both_backends = a.backends;
  options.noise = !a.backends;  // the backends are compared on noise-free images
  options.threads = a.threads;
  if (const std::string bad = options.Check(); !bad.empty()) {
    std::cerr << "geoloc check: --threads: " << bad << "\n";
    return kExitBadInput;
  }
  std::optional<harness::StagedFile> json_out;  // claimed before the views render
  if (!a.json.empty()) {
    harness::RefuseOverwritingInputs(a.json, {a.ground}, "--json");
    json_out.emplace(a.json, "--json");
  }
  const auto grid = harness::TagAcceptanceGrid(a.ground);
  harness::AprilTagDetector detector;
  std::vector<harness::TagCheckResult> results;
  const auto t0 = std::chrono::steady_clock::now();
  if (a.verbose) {
    std::printf("| depression | range m | tag m | distortion | spp | embree centre px |%s\n",
                a.backends ? " osmesa centre px | between px | grey diff |" : "");
  }
  for (const auto& c : grid) {
    results.push_back(harness::CheckTagView(c, options, detector));
    const auto& r = results.back();
    if (!a.verbose) continue;
    std::printf("| %4.0f | %5.0f | %3.1f | %d | %d | %s |", c.depression_deg, c.slant_range_m,
                c.tag_size_m, c.distortion ? 1 : 0, c.spp,
                r.embree_detected ? std::to_string(r.embree_centre_px).c_str() : "missed");
    if (a.backends) {
      std::printf(" %s | %.4f | %.3f |",
                  r.osmesa_detected ? std::to_string(r.osmesa_centre_px).c_str() : "missed",
                  r.between_px, r.grey_diff);
    }
    std::printf("\n");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const harness::TagGridSummary s = harness::SummariseTagGrid(results, a.backends);
  std::printf(
      "%d views (depression 30/45/60 deg x range 30/60/120 m x tag 0.5/1/2 m x distortion "
      "off/on x 1/4 spp), %s, %.1f s\n",
      s.cases, a.backends ? "no sensor noise, Embree and OSMesa" : "sensor noise on, Embree",
      seconds);
  std::printf("embree: %d detected; centre %.3f px rms, %.3f max; corners %.3f px rms, %.3f max\n",
              s.embree_detected, s.centre_rms_px, s.centre_max_px, s.corner_rms_px,
              s.corner_max_px);
  if (a.backends) {
    std::printf(
        "osmesa: %d detected; centre %.3f px rms, %.3f max vs analytic; vs embree %.3f px rms, "
        "%.3f max; grey difference %.3f max\n",
        s.osmesa_detected, s.osmesa_centre_rms_px, s.osmesa_centre_max_px, s.between_rms_px,
        s.between_max_px, s.grey_diff_max);
  }
  if (json_out) json_out->Commit(ToJson(s, a.backends).dump(2) + "\n");
  for (const std::string& f : s.failures) std::printf("FAILED: %s\n", f.c_str());
  std::printf("%s\n", s.failures.empty() ? "every bound holds" : "some bounds fail");
  return s.failures.empty() ? kExitOk : kExitCheckFailed;
}

}  // namespace

CommandRunner AddCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(kCheckCommand.name, kCheckCommand.description);
  cmd->add_flag("--backends", args->backends,
                "Also render with OSMesa and compare the backends (noise-free images)");
  cmd->add_flag("--verbose", args->verbose, "One line per view");
  cmd->add_option("--ground", args->ground, "Ground texture of the views")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write the summary as JSON to this file");
  cmd->add_option("--threads", args->threads, "Render threads per view");
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
