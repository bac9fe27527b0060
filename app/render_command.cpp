// `geoloc render`: the camera frames of a scenario's flight at the truth
// poses, as PNGs with a JSON sidecar each (docs/renderer.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/scenes/scenario_loader.h"
#include "imaging_commands.h"

namespace geoloc::app {
namespace {

struct RenderArgs {
  std::string scenario_path;
  std::string frames;  // "A:B" (half-open), "A" or "" for all
  std::string out_dir;
  int threads = 0;
  ScenarioOverrides overrides;
};

// Parses "A:B" / "A" / "A:" / ":B" against [0, count). Returns an error or "".
std::string ParseFrames(const std::string& text, int count, int* first, int* last) {
  *first = 0;
  *last = count;
  if (text.empty()) return "";
  const auto colon = text.find(':');
  try {
    size_t used = 0;
    if (colon == std::string::npos) {
      *first = std::stoi(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
      *last = *first + 1;
    } else {
      const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
      if (!a.empty()) {
        *first = std::stoi(a, &used);
        if (used != a.size()) throw std::invalid_argument(a);
      }
      if (!b.empty()) {
        *last = std::stoi(b, &used);
        if (used != b.size()) throw std::invalid_argument(b);
      }
    }
  } catch (const std::exception&) {
    return "--frames " + text + ": expected A:B (frames A to B-1), A, A: or :B";
  }
  if (*first < 0 || *last > count || *first >= *last) {
    return "--frames " + text + ": the flight has frames 0.." + std::to_string(count - 1) +
           " (give A < B within [0, " + std::to_string(count) + "])";
  }
  return "";
}

std::string FrameName(const char* prefix, int frame, const char* extension) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%06d.%s", prefix, frame, extension);
  return name;
}

int Run(const RenderArgs& a) {
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
  if (!scenario.has_world) {
    std::cerr << "geoloc render: " << a.scenario_path
              << ": no world: block; add world: {ground: ..., tags: [...]} "
                 "(docs/scenario-format.md)\n";
    return kExitBadInput;
  }
  int first = 0, last = 0;
  if (const std::string bad = ParseFrames(a.frames, scenes::FrameCount(scenario), &first, &last);
      !bad.empty()) {
    std::cerr << "geoloc render: " << bad << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) {
    std::cerr << "geoloc render: cannot create " << a.out_dir << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<renderer::FrameRenderer> backend =
      renderer::MakeFrameRenderer(scenario, a.threads);
  const renderer::FrameRenderer& r = *backend;
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "scene: " << r.mesh().triangle_count << " triangles, " << r.mesh().tags.size()
            << " tags; "
            << (scenario.renderer == scenes::RendererBackend::kOsmesa ? "osmesa" : "embree")
            << " backend, " << r.camera_model().intrinsics().width_px << "x"
            << r.camera_model().intrinsics().height_px << "x" << scenario.render.spp
            << " samples (set-up " << setup_ms << " ms)\n";
  const std::filesystem::path dir(a.out_dir);
  for (int k = first; k < last; ++k) {
    const renderer::RenderedFrame frame = r.Render(k);
    std::vector<std::pair<std::string, std::string>> files;
    const std::string image = FrameName("frame", k, "png");
    renderer::WritePng((dir / image).string(), frame.image);
    files.emplace_back("image", image);
    if (scenario.render.depth_exr) {
      const std::string depth = FrameName("depth", k, "exr");
      renderer::WholeFilm(frame).WriteDepthExr((dir / depth).string());
      files.emplace_back("depth", depth);
    }
    if (scenario.render.id_mask) {
      const std::string mask = FrameName("mask", k, "png");
      renderer::WholeFilm(frame).WriteTagMask((dir / mask).string());
      files.emplace_back("mask", mask);
    }
    const std::string sidecar = FrameName("frame", k, "json");
    harness::WriteFileAtomically((dir / sidecar).string(), r.Sidecar(frame, files).dump(2) + "\n");
    int in_view = 0;
    for (const auto& tag : r.mesh().TagsAt(frame.time_s)) {
      in_view += renderer::ProjectTag(r.camera_model(), frame.nav_from_camera, tag).in_view;
    }
    std::printf("frame %d t=%.2f s: %.1f ms render + %.1f ms develop, %d tag(s) in view -> %s\n", k,
                frame.time_s, frame.render_ms, frame.develop_ms, in_view,
                (dir / image).string().c_str());
  }
  return kExitOk;
}

}  // namespace

CommandRunner AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(kRenderCommand.name, kRenderCommand.description);
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file with a world: block")
      ->required();
  cmd->add_option("--frames", args->frames, "Frames A:B (A to B-1), A, A: or :B; default all");
  cmd->add_option("--out", args->out_dir, "Output directory (created if missing)")->required();
  cmd->add_option("--threads", args->threads, "Rendering threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  args->overrides.AddTo(cmd);
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
