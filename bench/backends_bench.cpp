// Both image backends on one scenario (scenes/tags/overflight_tags.yaml at
// 1280 x 960, sun shadows on: ray-traced in one, a shadow map in the other): ms per frame
// at 1 and 4 spp with 1 and 2 threads, in one run, then a cross-check of the
// same noise-free frames (mean absolute grey difference, each tag's detected
// centre in both images and against the analytic centre) over a few poses.
//
// llvmpipe reads LP_NUM_THREADS once per process, so each OSMesa thread count
// runs in a forked child (before this process makes any GL context).
//
//   build/bench/backends_bench [SCENARIO] [--frames N]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/osmesa_frame_renderer.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using geoloc::renderer::EmbreeFrameRenderer;
using geoloc::renderer::OsmesaFrameRenderer;

geoloc::scenes::Scenario Load(const std::string& path, int spp, bool noise) {
  std::vector<std::string> o = {"camera.width_px=1280", "camera.height_px=960",
                                "render.spp=" + std::to_string(spp)};
  if (!noise) {
    o.push_back("render.noise.electrons_at_white=0");
    o.push_back("render.noise.read_noise_e=0");
  }
  return geoloc::scenes::LoadScenario(path, o);
}

// Mean ms per frame (render + develop) over `frames` frames after a warm-up.
template <typename R>
double MsPerFrame(const R& r, int first, int frames) {
  r.Render(first);
  double total = 0.0;
  for (int k = 0; k < frames; ++k) {
    const auto f = r.Render(first + 1 + k);
    total += f.render_ms + f.develop_ms;
  }
  return total / frames;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml";
  int frames = 4;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else {
      path = a;
    }
  }
  const int mid = geoloc::scenes::FrameCount(Load(path, 1, true)) / 2;
  std::map<std::pair<int, int>, double> osmesa_ms;  // (threads, spp)
  for (const int threads : {1, 2}) {
    int fds[2];
    if (pipe(fds) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      std::string out;
      try {
        for (const int spp : {1, 4}) {
          const OsmesaFrameRenderer r(Load(path, spp, true), threads);
          out += std::to_string(spp) + " " + std::to_string(MsPerFrame(r, mid, frames)) + "\n";
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        _exit(2);
      }
      if (write(fds[1], out.data(), out.size()) < 0) _exit(3);
      _exit(0);
    }
    close(fds[1]);
    std::string text;
    char buf[256];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, n);
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return 1;
    int spp = 0;
    double ms = 0.0;
    for (const char* p = text.c_str(); std::sscanf(p, "%d %lf", &spp, &ms) == 2;) {
      osmesa_ms[{threads, spp}] = ms;
      p = std::strchr(p, '\n');
      if (!p) break;
      ++p;
    }
  }
  std::printf("scenario %s, 1280 x 960, shadows on, mean of %d frames after one warm-up\n",
              path.c_str(), frames);
  std::printf("%-8s %4s %8s %14s\n", "backend", "spp", "threads", "ms/frame");
  for (const int spp : {1, 4}) {
    for (const int threads : {1, 2}) {
      const EmbreeFrameRenderer r(Load(path, spp, true), threads);
      std::printf("%-8s %4d %8d %14.1f\n", "embree", spp, threads, MsPerFrame(r, mid, frames));
      std::printf("%-8s %4d %8d %14.1f\n", "osmesa", spp, threads, osmesa_ms[{threads, spp}]);
      std::fflush(stdout);
    }
  }

  // Cross-check, noise off: a few frames of the flight.
  std::printf(
      "\ncross-check, no noise (frame: grey diff; per tag: |osmesa-embree|, "
      "|embree-truth|, |osmesa-truth| centre px)\n");
  for (const int spp : {1, 4}) {
    const geoloc::scenes::Scenario s = Load(path, spp, false);
    const EmbreeFrameRenderer embree(s, 2);
    const OsmesaFrameRenderer osmesa(s, 2);
    geoloc::harness::AprilTagDetectorOptions options;
    options.families = {"tag36h11", "tag25h9"};
    geoloc::harness::AprilTagDetector detector(options);
    const int count = geoloc::scenes::FrameCount(s);
    double worst_diff = 0.0, worst_between = 0.0, worst_truth = 0.0;
    for (int frame = 0; frame < count; frame += std::max(1, count / 8)) {
      const auto a = embree.Render(frame);
      const auto b = osmesa.Render(frame);
      double sum = 0.0;
      for (size_t i = 0; i < a.image.pixels.size(); ++i) {
        sum += std::abs(int{a.image.pixels[i]} - int{b.image.pixels[i]});
      }
      const double diff = sum / static_cast<double>(a.image.pixels.size());
      worst_diff = std::max(worst_diff, diff);
      std::printf("spp %d frame %3d: grey diff %.3f", spp, frame, diff);
      const auto da = detector.Detect(a.image.pixels.data(), a.image.width, a.image.height);
      const auto db = detector.Detect(b.image.pixels.data(), b.image.width, b.image.height);
      for (const auto& tag : embree.mesh().tags) {
        const auto truth =
            geoloc::renderer::ProjectTag(embree.camera_model(), a.nav_from_camera, tag);
        if (!truth.in_view) continue;
        const auto find = [&](const std::vector<geoloc::harness::AprilTagDetection>& d) {
          for (const auto& x : d) {
            if (x.id == tag.spec.id && x.family == tag.spec.family) return &x;
          }
          return static_cast<const geoloc::harness::AprilTagDetection*>(nullptr);
        };
        const auto* x = find(da);
        const auto* y = find(db);
        if (!x || !y) {
          std::printf("  [tag %d: %s]", tag.spec.id,
                      !x && !y ? "missed by both"
                      : !x     ? "missed by embree"
                               : "missed by osmesa");
          continue;
        }
        const double between = (x->centre_px - y->centre_px).norm();
        const double te = (x->centre_px - truth.centre.px).norm();
        const double to = (y->centre_px - truth.centre.px).norm();
        worst_between = std::max(worst_between, between);
        worst_truth = std::max({worst_truth, te, to});
        std::printf("  [tag %d: %.3f %.3f %.3f]", tag.spec.id, between, te, to);
      }
      std::printf("\n");
    }
    std::printf("spp %d worst: grey diff %.3f, osmesa-embree %.3f px, vs truth %.3f px\n", spp,
                worst_diff, worst_between, worst_truth);
  }
  return 0;
}
