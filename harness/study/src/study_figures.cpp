#include "study_figures.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "study_text.h"

namespace geoloc::harness::study {
namespace {

using nlohmann::json;

// Statistics of `e` with the standard error of the rms (delta method on
// the mean square: se(rms) = se(mean e^2) / (2 rms)).
json QuantityJson(const std::vector<double>& e, const std::string& unit,
                  std::optional<double> crlb_sigma) {
  const ErrorStats s = Summarize(e);
  double se = 0.0;
  if (s.count > 1 && s.rms > 0.0) {
    const double ms = s.rms * s.rms;
    double ss = 0.0;
    for (double x : e) ss += (x * x - ms) * (x * x - ms);
    se = std::sqrt(ss / (s.count - 1) / s.count) / (2.0 * s.rms);
  }
  json q = {{"unit", unit},         {"count", s.count},       {"rms", Finite(s.rms)},
            {"rms_se", Finite(se)}, {"mean", Finite(s.mean)}, {"std", Finite(s.std)},
            {"max", Finite(s.max)}};
  q["crlb_sigma"] = crlb_sigma ? Finite(*crlb_sigma) : json();
  return q;
}

}  // namespace

json DetectionJson(const DetectionStats& d) {
  json misses = json::object();
  for (const auto& [cause, count] : d.misses) misses[cause] = count;
  const auto rate = [](int detected, int in_view) {
    return in_view > 0 ? json(static_cast<double>(detected) / in_view) : json();
  };
  return {{"frames", d.frames},
          {"goi_in_view", d.goi_in_view},
          {"goi_detected", d.goi_detected},
          {"target_in_view", d.target_in_view},
          {"target_detected", d.target_detected},
          {"detection_rate",
           rate(d.goi_detected + d.target_detected, d.goi_in_view + d.target_in_view)},
          {"goi_detection_rate", rate(d.goi_detected, d.goi_in_view)},
          {"target_detection_rate", rate(d.target_detected, d.target_in_view)},
          {"error_px",
           {{"count", d.error_px.count},
            {"rms", Finite(d.error_px.rms)},
            {"mean", Finite(d.error_px.mean)},
            {"std", Finite(d.error_px.std)},
            {"max", Finite(d.error_px.max)}}},
          {"error_max_px", Finite(d.error_max_px)},
          {"misses", misses}};
}

json FiguresJson(const MonteCarloResult& r) {
  json figures = json::object();
  for (size_t k = 0; k < r.methods.size(); ++k) {
    const MethodStats& m = r.methods[k];
    std::vector<double> north, east, up, horizontal, h, yaw;
    for (const RunResult& run : r.runs) {
      if (k >= run.methods.size() || !run.methods[k].ok) continue;
      const MethodResult& x = run.methods[k];
      north.push_back(x.target_error_ned_m.x());
      east.push_back(x.target_error_ned_m.y());
      up.push_back(-x.target_error_ned_m.z());
      horizontal.push_back(std::hypot(x.target_error_ned_m.x(), x.target_error_ned_m.y()));
      h.push_back(x.h_error_m);
      yaw.push_back(x.yaw_bias_error_deg);
    }
    // The bounds that apply: delta psi and h for every calibrating method
    // (they calibrate on the GOI's bearings), the target for the fused one.
    std::optional<double> yaw_bound, h_bound, n_bound, e_bound, up_bound, hz_bound;
    if (r.crlb.ok && m.calibrates) {
      yaw_bound = r.crlb.yaw_bias_sigma_deg;
      h_bound = r.crlb.h_sigma_m;
    }
    if (r.crlb.ok && m.name == "joint_fused") {
      const Eigen::Vector3d& t = r.crlb.target_sigma_ned_m;
      n_bound = t.x();
      e_bound = t.y();
      up_bound = t.z();
      hz_bound = std::hypot(t.x(), t.y());
    }
    json q = json::object();
    q["north_m"] = QuantityJson(north, "m", n_bound);
    q["east_m"] = QuantityJson(east, "m", e_bound);
    q["horizontal_m"] = QuantityJson(horizontal, "m", hz_bound);
    if (m.calibrates) {
      q["up_m"] = QuantityJson(up, "m", up_bound);
      q["h_m"] = QuantityJson(h, "m", h_bound);
      q["yaw_bias_deg"] = QuantityJson(yaw, "deg", yaw_bound);
    }
    int failed = 0;
    json reasons = json::object();
    for (const auto& [reason, count] : m.failures) {
      reasons[reason] = count;
      failed += count;
    }
    figures[m.name] = {{"calibrates", m.calibrates}, {"succeeded", m.succeeded},
                       {"capped", m.capped},         {"failed", failed},
                       {"failures", reasons},        {"quantities", q}};
  }
  return figures;
}

json RunErrorsJson(const MonteCarloResult& r) {
  json out = json::object();
  for (size_t k = 0; k < r.methods.size(); ++k) {
    json runs = json::array(), n = json::array(), e = json::array(), up = json::array(),
         h = json::array(), yaw = json::array();
    for (const RunResult& run : r.runs) {
      runs.push_back(run.run_index);
      const bool ok = k < run.methods.size() && run.methods[k].ok;
      const MethodResult* x = ok ? &run.methods[k] : nullptr;
      n.push_back(ok ? Finite(x->target_error_ned_m.x()) : json());
      e.push_back(ok ? Finite(x->target_error_ned_m.y()) : json());
      up.push_back(ok ? Finite(-x->target_error_ned_m.z()) : json());
      h.push_back(ok ? Finite(x->h_error_m) : json());
      yaw.push_back(ok ? Finite(x->yaw_bias_error_deg) : json());
    }
    out[r.methods[k].name] = {{"run", runs}, {"north_m", n}, {"east_m", e},
                              {"up_m", up},  {"h_m", h},     {"yaw_bias_deg", yaw}};
  }
  return out;
}

}  // namespace geoloc::harness::study
