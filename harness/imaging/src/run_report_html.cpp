#include "geoloc/harness/imaging/run_report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/io/html_report.h"
#include "geoloc/harness/outputs/report_tables.h"
#include "geoloc/harness/outputs/top_view.h"

namespace geoloc::harness {

using nlohmann::json;

namespace {

// The crop around a sighting's corners (analytic and detected), padded, in
// the image, every `step`-th pixel so that no side exceeds kSnapshotMaxSidePx.
FrameSnapshot Crop(const FrameObservation& f, const char* object, const PointSighting& s,
                   const renderer::ImageU8& image) {
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  auto add = [&](const Eigen::Vector2d& p) {
    u_lo = std::min(u_lo, p.x()), u_hi = std::max(u_hi, p.x());
    v_lo = std::min(v_lo, p.y()), v_hi = std::max(v_hi, p.y());
  };
  for (const Eigen::Vector2d& p : s.detected_corners_px) add(p);
  if (s.truth_corners) {
    for (const Eigen::Vector2d& p : s.truth_corners_px) add(p);
  }
  const double pad = std::max(6.0, 0.35 * std::max(u_hi - u_lo, v_hi - v_lo));
  auto clamp = [](double x, int hi) { return std::clamp(static_cast<int>(std::floor(x)), 0, hi); };
  const int u0 = clamp(u_lo - pad, image.width - 1), u1 = clamp(u_hi + pad, image.width - 1);
  const int v0 = clamp(v_lo - pad, image.height - 1), v1 = clamp(v_hi + pad, image.height - 1);
  const int side = std::max(u1 - u0, v1 - v0) + 1;
  FrameSnapshot snap;
  snap.frame_index = f.frame_index;
  snap.time_s = f.time_s;
  snap.object = object;
  snap.u0_px = u0;
  snap.v0_px = v0;
  snap.step = (side + kSnapshotMaxSidePx - 1) / kSnapshotMaxSidePx;
  snap.sighting = s;
  renderer::ImageU8& c = snap.crop;
  c.channels = image.channels;
  c.width = (u1 - u0) / snap.step + 1;
  c.height = (v1 - v0) / snap.step + 1;
  c.pixels.reserve(static_cast<size_t>(c.width) * c.height * c.channels);
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      const size_t at = (static_cast<size_t>(v0 + snap.step * y) * image.width + u0 +
                         static_cast<size_t>(snap.step) * x) *
                        image.channels;
      for (int ch = 0; ch < image.channels; ++ch) c.pixels.push_back(image.pixels[at + ch]);
    }
  }
  return snap;
}

json PixelRow(const std::string& series, const Eigen::Vector2d& p, int order) {
  return {{"series", series}, {"u_px", p.x()}, {"v_px", p.y()}, {"order", order}};
}

// The crop as an image mark under the corners: pixel (x, y) of the crop
// covers frame pixels u0 + step x +- step/2 (OpenCV: pixel centres at
// integers), so the image spans [u0 - step/2, u0 + step (w - 1/2)].
json SnapshotSpec(const FrameSnapshot& s) {
  const double half = 0.5 * s.step;
  const double u_lo = s.u0_px - half, u_hi = s.u0_px + s.step * s.crop.width - half;
  const double v_lo = s.v0_px - half, v_hi = s.v0_px + s.step * s.crop.height - half;
  const double zoom = 320.0 / std::max(s.crop.width, s.crop.height);
  const int width = static_cast<int>(std::lround(zoom * s.crop.width));
  const int height = static_cast<int>(std::lround(zoom * s.crop.height));
  const json x_scale = {{"domain", {u_lo, u_hi}}, {"nice", false}, {"zero", false}};
  const json y_scale = {
      {"domain", {v_lo, v_hi}}, {"nice", false}, {"zero", false}, {"reverse", true}};
  json image_layer = {
      {"name", "frame"},
      {"data", {{"values", {{{"url", renderer::PngDataUri(s.crop)}, {"u", u_lo}, {"v", v_lo}}}}}},
      {"mark",
       {{"type", "image"},
        {"width", width},
        {"height", height},
        {"align", "left"},
        {"baseline", "top"},
        {"aspect", false},
        {"smooth", false}}},
      {"encoding",
       {{"x", {{"field", "u"}, {"type", "quantitative"}, {"scale", x_scale}, {"title", "u, px"}}},
        {"y", {{"field", "v"}, {"type", "quantitative"}, {"scale", y_scale}, {"title", "v, px"}}},
        {"url", {{"field", "url"}, {"type", "nominal"}}}}}};
  json corners = json::array(), centres = json::array();
  const PointSighting& p = s.sighting;
  if (p.truth_corners) {
    for (int i = 0; i <= 4; ++i)
      corners.push_back(PixelRow("analytic", p.truth_corners_px[i % 4], i));
    centres.push_back(PixelRow("analytic", p.truth_px, 0));
  }
  for (int i = 0; i <= 4; ++i)
    corners.push_back(PixelRow("detected", p.detected_corners_px[i % 4], i));
  centres.push_back(PixelRow("detected", p.measured_px, 0));
  const json color = {
      {"field", "series"},
      {"type", "nominal"},
      {"title", ""},
      {"scale", {{"domain", {"analytic", "detected"}}, {"range", {"#00c0ff", "#ff3030"}}}}};
  auto layer = [&](const char* name, const json& rows, const json& mark, bool lines) {
    json enc = {{"x", {{"field", "u_px"}, {"type", "quantitative"}, {"scale", x_scale}}},
                {"y", {{"field", "v_px"}, {"type", "quantitative"}, {"scale", y_scale}}},
                {"color", color}};
    if (lines) {
      enc["detail"] = {{"field", "series"}};
      enc["order"] = {{"field", "order"}, {"type", "quantitative"}};
    }
    return json{{"name", name}, {"data", {{"values", rows}}}, {"mark", mark}, {"encoding", enc}};
  };
  return {
      {"width", width},
      {"height", height},
      {"layer",
       {image_layer,
        layer("corners", corners, {{"type", "line"}, {"strokeWidth", 1.5}, {"clip", true}}, true),
        layer("centres", centres,
              {{"type", "point"}, {"shape", "cross"}, {"size", 80}, {"clip", true}}, false)}}};
}

}  // namespace

void FrameSnapshotCollector::Keep(Kept& kept, const FrameObservation& f, const char* object,
                                  const PointSighting& s, const renderer::ImageU8& image) {
  if (!s.detected || !s.detected_corners || image.pixels.empty()) return;
  if (kept.offers++ % kept.stride != 0) return;
  kept.snapshots.push_back(Crop(f, object, s, image));
  if (static_cast<int>(kept.snapshots.size()) == 2 * kKept) {  // keep every other one
    std::vector<FrameSnapshot> thinned;
    for (size_t i = 0; i < kept.snapshots.size(); i += 2) {
      thinned.push_back(std::move(kept.snapshots[i]));
    }
    kept.snapshots = std::move(thinned);
    kept.stride *= 2;
  }
}

void FrameSnapshotCollector::Offer(const FrameObservation& f, const renderer::ImageU8& image) {
  Keep(goi_, f, "goi", f.goi, image);
  Keep(target_, f, "target", f.target, image);
}

std::vector<FrameSnapshot> FrameSnapshotCollector::Pick() const {
  std::vector<FrameSnapshot> out;
  for (const Kept* k : {&goi_, &target_}) {
    const int n = static_cast<int>(k->snapshots.size());
    const int take = std::min(n, per_object_);
    // The first and the last detection (far and near), and evenly between.
    for (int i = 0; i < take; ++i) {
      const int at =
          take == 1 ? 0 : static_cast<int>(std::lround(double(i) * (n - 1) / (take - 1)));
      out.push_back(k->snapshots[at]);
    }
  }
  return out;
}

std::string RunReportHtml(const scenes::Scenario& scenario, const Observations& obs,
                          const RunResult& result, SourceMode mode, const std::string& failure,
                          const RunProvenance& provenance, const std::string& scenario_text,
                          const std::vector<FrameSnapshot>& snapshots) {
  HtmlReport page(
      std::string(mode == SourceMode::kRecorded ? "geoloc estimate: " : "geoloc run: ") +
      scenario.name + (failure.empty() ? "" : ": FAILED"));
  if (!failure.empty()) page.Paragraph("FAILED: " + failure + ".");
  page.Paragraph("Scenario " + scenario.source_path + ", " + SourceModeName(mode) +
                 " frames, seed " + std::to_string(provenance.seed) + "; geoloc " +
                 provenance.version + " (" + provenance.source_revision + "). " +
                 std::to_string(obs.frames_flown) + " frames flown, GOI seen in " +
                 std::to_string(result.goi_bearings) + ", target in " +
                 std::to_string(result.target_bearings) +
                 "; single shot at t = " + FixedText(obs.target_shot_time_s, 2) + " s.");
  page.Heading("Estimates");
  page.Table(MethodTableHeader(obs.truth_known), MethodTableRows(result, obs.truth_known));
  const std::string plane_note = SharedPlaneNote(scenario, obs);
  if (!plane_note.empty()) page.Paragraph(plane_note);

  page.Heading("Top view");
  const TopViewFigures top = TopViewSpecs(scenario, obs, result);
  AddTopViewFigures(page, top,
                    "North up, east right, metres from geodetic_origin: the UAV's true and "
                    "measured (navigation) track, the GOI and the target, the UAV at the single "
                    "shot, and each method's target estimate.");

  page.Heading("Detection");
  json errors = json::array();
  if (obs.truth_known.camera_pose) {
    for (const FrameObservation& f : obs.frames) {
      for (const auto& [object, s] : {std::pair{"goi", &f.goi}, std::pair{"target", &f.target}}) {
        if (!s->detected || !s->in_view) continue;
        errors.push_back({{"frame", f.frame_index},
                          {"time_s", f.time_s},
                          {"object", object},
                          {"error_px", (s->measured_px - s->truth_px).norm()}});
      }
    }
  }
  const DetectionStats det = SummarizeDetections(obs);
  page.Table(DetectionTableHeader(), {DetectionTableRow("this flight", det)});
  if (errors.empty()) {
    page.Paragraph("No detection of an object in view with a known true pixel: no error to plot.");
  } else {
    const json spec = {{"width", 700},
                       {"height", 240},
                       {"data", {{"values", errors}}},
                       {"mark", {{"type", "point"}, {"filled", true}, {"size", 25}}},
                       {"encoding",
                        {{"x", {{"field", "frame"}, {"type", "quantitative"}, {"title", "frame"}}},
                         {"y",
                          {{"field", "error_px"},
                           {"type", "quantitative"},
                           {"title", "|detected - analytic|, px"}}},
                         {"color", {{"field", "object"}, {"type", "nominal"}}},
                         {"tooltip", json::array({{{"field", "frame"}},
                                                  {{"field", "object"}},
                                                  {{"field", "error_px"}, {"format", ".3f"}}})}}}};
    page.Figure(
        "detection-error", "Detection error per frame", spec,
        mode == SourceMode::kSynthetic
            ? "Synthetic frames: the pixel noise added to the analytic projection."
            : "|detected - analytic| centre of the GOI's and the target's tags, pixels, "
              "in every frame in which they were detected in view (detections.csv's error_px).");
  }
  if (!snapshots.empty()) {
    page.Heading("Frames");
    page.Paragraph(
        "Rendered frames cropped around a tag (every step-th pixel, so that no crop "
        "exceeds " +
        std::to_string(kSnapshotMaxSidePx) +
        " pixels a side): the analytic corners and centre (blue) and the detector's "
        "(red), frame pixel coordinates.");
    for (const FrameSnapshot& s : snapshots) {
      page.Figure(
          "frame-" + std::to_string(s.frame_index) + "-" + s.object,
          "Frame " + std::to_string(s.frame_index) + " (t = " + FixedText(s.time_s, 2) + " s), " +
              s.object,
          SnapshotSpec(s),
          "Crop from pixel (" + std::to_string(s.u0_px) + ", " + std::to_string(s.v0_px) +
              "), step " + std::to_string(s.step) + "; centre error " +
              (s.sighting.in_view
                   ? FixedText((s.sighting.measured_px - s.sighting.truth_px).norm(), 3) + " px."
                   : std::string("unknown (the centre is out of the image).")));
    }
  }
  page.Heading("Scenario");
  page.Preformatted(scenario_text);
  return page.Html();
}

}  // namespace geoloc::harness
