#include "geoloc/harness/outputs/top_view.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "geoloc/harness/io/html_report.h"

namespace geoloc::harness {

using nlohmann::json;

EllipseOutline ErrorEllipseOutline(const Eigen::Vector2d& c, const Eigen::Matrix2d& p, double sigma,
                                   int points) {
  EllipseOutline out;
  if (!p.allFinite() || !c.allFinite()) {
    out.message = "covariance or centre not finite";
    return out;
  }
  const double scale = std::max(std::abs(p(0, 0)), std::abs(p(1, 1)));
  if (std::abs(p(0, 1) - p(1, 0)) > 1e-9 * scale) {
    out.message = "covariance not symmetric";
    return out;
  }
  // The principal axes: P = V diag(l) V^T; the contour is c + sigma V diag(sqrt l) (cos t, sin t).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(p);
  const Eigen::Vector2d l = eigen.eigenvalues();  // ascending
  if (eigen.info() != Eigen::Success || !(l(0) > 0.0)) {
    out.message = "covariance not positive definite (eigenvalues " + std::to_string(l(0)) + ", " +
                  std::to_string(l(1)) + " m^2)";
    return out;
  }
  const Eigen::Matrix2d v = eigen.eigenvectors();
  const Eigen::Vector2d axes = sigma * l.cwiseSqrt();
  out.ok = true;
  out.semi_minor_m = axes(0);
  out.semi_major_m = axes(1);
  const int n = std::max(points, 4);
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * M_PI * (i % n) / n;
    out.points.push_back(c + v * Eigen::Vector2d(axes(0) * std::cos(t), axes(1) * std::sin(t)));
  }
  return out;
}

namespace {

struct Bounds {
  double n0 = std::numeric_limits<double>::infinity(), n1 = -n0;
  double e0 = n0, e1 = -n0;
  void Add(double n, double e) {
    n0 = std::min(n0, n), n1 = std::max(n1, n);
    e0 = std::min(e0, e), e1 = std::max(e1, e);
  }
  // Square domains about the centre (north and east at one scale), padded.
  std::pair<json, json> Domains(double pad, double min_half_span) const {
    const double half = std::max(min_half_span, (1.0 + pad) * 0.5 * std::max(n1 - n0, e1 - e0));
    const double cn = 0.5 * (n0 + n1), ce = 0.5 * (e0 + e1);
    return {json::array({ce - half, ce + half}), json::array({cn - half, cn + half})};
  }
};

json Row(const std::string& kind, const std::string& series, const Eigen::Vector3d& p_in_nav,
         int order = 0) {
  return {{"kind", kind},
          {"series", series},
          {"north_m", p_in_nav.x()},
          {"east_m", p_in_nav.y()},
          {"order", order}};
}

// A layer over the rows of one kind; x east, y north at the figure's domains.
json Layer(const std::string& kind, const json& mark, const std::pair<json, json>& domains,
           bool lines) {
  json enc = {{"x",
               {{"field", "east_m"},
                {"type", "quantitative"},
                {"title", "east, m"},
                {"scale", {{"domain", domains.first}, {"nice", false}, {"zero", false}}}}},
              {"y",
               {{"field", "north_m"},
                {"type", "quantitative"},
                {"title", "north, m"},
                {"scale", {{"domain", domains.second}, {"nice", false}, {"zero", false}}}}},
              {"color", {{"field", "series"}, {"type", "nominal"}, {"title", ""}}},
              {"tooltip", json::array({{{"field", "series"}},
                                       {{"field", "north_m"}, {"format", ".2f"}},
                                       {{"field", "east_m"}, {"format", ".2f"}}})}};
  if (lines) {
    enc["detail"] = {{"field", "series"}};
    enc["order"] = {{"field", "order"}, {"type", "quantitative"}};
  } else {
    // The colour legend lists every series, the tracks' too; a shape legend
    // beside it would list only the points.
    enc["shape"] = {{"field", "series"}, {"type", "nominal"}, {"legend", nullptr}};
  }
  return {{"name", kind},
          {"transform", json::array({{{"filter", "datum.kind === '" + kind + "'"}}})},
          {"mark", mark},
          {"encoding", enc}};
}

json Chart(const json& rows, const std::pair<json, json>& domains, bool tracks) {
  json layers = json::array();
  if (tracks) {
    layers.push_back(Layer("track", {{"type", "line"}, {"strokeWidth", 1.5}}, domains, true));
  }
  layers.push_back(Layer("ellipse", {{"type", "line"}, {"strokeDash", {4, 2}}}, domains, true));
  layers.push_back(Layer("point",
                         {{"type", "point"}, {"filled", true}, {"size", 90}, {"opacity", 0.9}},
                         domains, false));
  return {{"width", 460},
          {"height", 460},
          {"data", {{"values", rows}}},
          {"layer", layers},
          {"config", {{"legend", {{"orient", "right"}}}}}};
}

}  // namespace

TopViewFigures TopViewSpecs(const scenes::Scenario& s, const Observations& obs,
                            const RunResult& result) {
  TopViewFigures out;
  const bool truth_points = obs.truth_known.points;
  const bool truth_poses = obs.truth_known.camera_pose;
  json flight = json::array(), zoom = json::array();
  Bounds flight_bounds, zoom_bounds;
  auto add = [](json& rows, Bounds& b, const json& row) {
    rows.push_back(row);
    b.Add(row["north_m"].get<double>(), row["east_m"].get<double>());
  };
  int k = 0;
  for (const FrameObservation& f : obs.frames) {
    if (truth_poses)
      add(flight, flight_bounds, Row("track", "UAV track (truth)", f.truth.p_in_nav, k));
    add(flight, flight_bounds, Row("track", "UAV track (measured)", f.nav.p_in_nav, k));
    ++k;
  }
  if (truth_points) {
    add(flight, flight_bounds, Row("point", "GOI (truth)", s.goi.p_in_nav));
    const Eigen::Vector3d target = s.target.PositionAt(obs.target_shot_time_s);
    add(flight, flight_bounds, Row("point", "target (truth)", target));
    add(zoom, zoom_bounds, Row("point", "target (truth)", target));
  }
  // The UAV at the single shot (Fig. 10's triangle): the frame nearest the shot time.
  const FrameObservation* shot = nullptr;
  for (const FrameObservation& f : obs.frames) {
    if (!shot || std::abs(f.time_s - obs.target_shot_time_s) <
                     std::abs(shot->time_s - obs.target_shot_time_s)) {
      shot = &f;
    }
  }
  if (shot) {
    add(flight, flight_bounds,
        Row("point", "UAV at the shot", truth_poses ? shot->truth.p_in_nav : shot->nav.p_in_nav));
  }
  for (const MethodResult& m : result.methods) {
    if (!m.ok) continue;
    add(flight, flight_bounds, Row("point", m.name, m.target_in_nav));
    add(zoom, zoom_bounds, Row("point", m.name, m.target_in_nav));
    ++out.estimates;
    if (!m.has_covariance) continue;
    const EllipseOutline e = ErrorEllipseOutline(m.target_in_nav.head<2>(),
                                                 m.target_covariance_ned_m2.topLeftCorner<2, 2>());
    if (!e.ok) {
      out.notes.push_back(m.name + ": no error ellipse: " + e.message);
      continue;
    }
    ++out.ellipses;
    for (size_t i = 0; i < e.points.size(); ++i) {
      const Eigen::Vector3d p(e.points[i].x(), e.points[i].y(), 0.0);
      add(zoom, zoom_bounds, Row("ellipse", m.name + " 1-sigma", p, static_cast<int>(i)));
    }
  }
  out.flight = Chart(flight, flight_bounds.Domains(0.08, 5.0), true);
  out.target_zoom = Chart(zoom, zoom_bounds.Domains(0.3, 1.0), false);
  return out;
}

void AddTopViewFigures(HtmlReport& page, const TopViewFigures& top,
                       const std::string& flight_caption) {
  page.Figure("top-view", "The flight (as the paper's Figs. 4 and 10)", top.flight, flight_caption);
  std::string notes;
  for (const std::string& n : top.notes) notes += " " + n + ".";
  page.Figure("target-zoom", "Around the target", top.target_zoom,
              "The true target, " + std::to_string(top.estimates) + " estimate(s) and " +
                  std::to_string(top.ellipses) +
                  " 1-sigma error ellipse(s) from the methods' own covariances (dashed)." + notes);
}

}  // namespace geoloc::harness
