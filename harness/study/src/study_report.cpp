#include "geoloc/harness/study/study_report.h"

#include <cmath>
#include <utility>

#include "geoloc/harness/io/html_report.h"
#include "geoloc/harness/outputs/report_tables.h"
#include "geoloc/harness/outputs/top_view.h"

namespace geoloc::harness {

using nlohmann::json;

RepresentativeRun RerunStudyRun(const scenes::Scenario& scenario, const MonteCarloOptions& options,
                                int point, std::uint64_t run_index, const RunWatch& watch) {
  RepresentativeRun run;
  run.point = point;
  run.run_index = run_index;
  run.mode = options.mode;
  run.scenario = scenario;
  RunWatch kept = watch;
  kept.observations = &run.observations;
  RunRecord record = MonteCarloRun(scenario, options)(static_cast<int>(run_index), kept);
  if (record.failed) {
    run.failure = record.failure_message;
  } else {
    run.result = std::move(record.result);
  }
  return run;
}

const std::vector<std::string>& StudyReportQuantities() {
  static const std::vector<std::string> q = {"horizontal_m", "up_m", "h_m", "yaw_bias_deg"};
  return q;
}

namespace {

const char* QuantityTitle(const std::string& q) {
  if (q == "horizontal_m") return "target horizontal error, m";
  if (q == "up_m") return "target up error, m";
  if (q == "h_m") return "error of h, m";
  if (q == "yaw_bias_deg") return "error of the yaw bias, deg";
  return "";
}

std::string Text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// The point's values of every axis but the first, "key=value, ...".
std::string OtherAxes(const json& study, const json& point) {
  std::string out;
  const json& axes = study["axes"];
  for (size_t a = 1; a < axes.size(); ++a) {
    const std::string key = axes[a]["keys"][0].get<std::string>();
    out += (out.empty() ? "" : ", ") + key + "=" + Text(point["values"][key]);
  }
  return out;
}

// A point for people: its label (budget) or its values (sweep).
std::string PointName(const json& study, const json& point) {
  if (!point["label"].get<std::string>().empty()) return point["label"].get<std::string>();
  std::string out;
  for (const json& axis : study["axes"]) {
    const std::string key = axis["keys"][0].get<std::string>();
    out += (out.empty() ? "" : ", ") + key + "=" + Text(point["values"][key]);
  }
  return out;
}

json Encoding(const std::string& field, const char* type, const std::string& title) {
  return {{"field", field}, {"type", type}, {"title", title}};
}

// One figure per quantity: x the first axis, the rms (line and points), a
// band of rms +- 2 standard errors, sigma (dashed) and the CRLB (black,
// dotted); a grid's other axes are one curve each, per method in columns.
void SweepCurves(HtmlReport& page, const json& study) {
  const json& axes = study["axes"];
  const std::string x_key = axes[0]["keys"][0].get<std::string>();
  bool numeric = true;
  for (const json& p : study["points"]) numeric = numeric && p["values"][x_key].is_number();
  const bool grid = axes.size() > 1;
  for (const std::string& q : StudyReportQuantities()) {
    json rows = json::array();
    std::string unit;
    for (const json& p : study["points"]) {
      for (const json& name : p["methods"]) {
        const json& m = p["figures"][name.get<std::string>()];
        if (!m["quantities"].contains(q)) continue;
        const json& f = m["quantities"][q];
        if (f["rms"].is_null()) continue;
        unit = f["unit"].get<std::string>();
        const double rms = f["rms"].get<double>();
        const double se = f["rms_se"].is_null() ? 0.0 : f["rms_se"].get<double>();
        json row = {{"x", p["values"][x_key]},
                    {"method", name},
                    {"series", grid ? OtherAxes(study, p) : name.get<std::string>()},
                    {"rms", rms},
                    {"rms_lo", std::max(0.0, rms - 2.0 * se)},
                    {"rms_hi", rms + 2.0 * se},
                    {"sigma", f["std"]},
                    {"crlb", f["crlb_sigma"]},
                    {"runs", f["count"]}};
        rows.push_back(row);
      }
    }
    if (rows.empty()) continue;
    json x = Encoding("x", numeric ? "quantitative" : "ordinal", x_key);
    if (!numeric) x["sort"] = axes[0]["values"];
    const json y = Encoding("rms", "quantitative", std::string(QuantityTitle(q)));
    const std::string series_title = !grid              ? "method"
                                     : axes.size() == 2 ? axes[1]["keys"][0].get<std::string>()
                                                        : "other axes";
    const json color = Encoding("series", "nominal", series_title);
    auto layer = [&](const char* name, const json& mark, const json& enc, const char* filter) {
      json l = {{"name", name}, {"mark", mark}, {"encoding", enc}};
      if (filter) l["transform"] = json::array({{{"filter", filter}}});
      return l;
    };
    json layers = json::array(
        {layer("band", {{"type", "area"}, {"opacity", 0.2}},
               {{"x", x},
                {"y", Encoding("rms_lo", "quantitative", QuantityTitle(q))},
                {"y2", {{"field", "rms_hi"}}},
                {"color", color}},
               nullptr),
         layer("rms_line", {{"type", "line"}}, {{"x", x}, {"y", y}, {"color", color}}, nullptr),
         layer("rms_points", {{"type", "point"}, {"filled", true}, {"size", 40}},
               {{"x", x},
                {"y", y},
                {"color", color},
                {"tooltip", json::array({{{"field", "x"}, {"title", x_key}},
                                         {{"field", "method"}},
                                         {{"field", "rms"}, {"format", ".4g"}},
                                         {{"field", "sigma"}, {"format", ".4g"}},
                                         {{"field", "crlb"}, {"format", ".4g"}},
                                         {{"field", "runs"}}})}},
               nullptr),
         layer("sigma", {{"type", "line"}, {"strokeDash", {5, 3}}},
               {{"x", x},
                {"y", Encoding("sigma", "quantitative", QuantityTitle(q))},
                {"color", color}},
               "isValid(datum.sigma)"),
         layer("crlb", {{"type", "line"}, {"color", "black"}, {"strokeDash", {2, 2}}},
               {{"x", x},
                {"y", Encoding("crlb", "quantitative", QuantityTitle(q))},
                {"detail", {{"field", "series"}}}},
               "isValid(datum.crlb)")});
    json spec = {{"data", {{"values", rows}}}};
    if (grid) {
      spec["facet"] = {{"column", {{"field", "method"}, {"type", "nominal"}, {"title", "method"}}}};
      spec["spec"] = {{"width", 260}, {"height", 220}, {"layer", layers}};
      spec["resolve"] = {{"scale", {{"y", "independent"}}}};
    } else {
      spec["width"] = 620;
      spec["height"] = 280;
      spec["layer"] = layers;
    }
    page.Figure("curve-" + q, std::string(QuantityTitle(q)) + " against " + x_key, spec,
                "rms over each point's runs (solid, with points; the band is rms +- 2 Monte Carlo "
                "standard errors), sigma (dashed: the standard deviation, what the bound "
                "limits) and the Cramer-Rao bound (black, dotted; where the quantity has one), " +
                    unit + ", against " + x_key +
                    (grid ? "; one curve per value of the other key(s), one column per method."
                          : "; one curve per method."));
  }
}

// One figure per quantity: per source alone, all together and the sum of the
// sources, the rms of each method as bars.
void BudgetBars(HtmlReport& page, const json& budget) {
  for (const std::string& q : StudyReportQuantities()) {
    json rows = json::array();
    std::vector<std::string> order;
    for (const json& s : budget["sources"]) order.push_back(s.get<std::string>());
    order.push_back("all");
    order.push_back("sum of sources");
    std::string unit, ratios;
    for (const json& name : budget["method_order"]) {
      const std::string method = name.get<std::string>();
      if (!budget["methods"].contains(method) || !budget["methods"][method].contains(q)) continue;
      const json& b = budget["methods"][method][q];
      unit = b["unit"].get<std::string>();
      auto bar = [&](const std::string& source, const json& moments) {
        const double ms = moments["mean_square"].get<double>();
        const double var = moments["variance"].get<double>();
        rows.push_back({{"source", source},
                        {"method", method},
                        {"rms", std::sqrt(std::max(0.0, ms))},
                        {"sigma", std::sqrt(std::max(0.0, var))}});
      };
      for (const json& s : budget["sources"])
        bar(s.get<std::string>(), b["sources"][s.get<std::string>()]);
      bar("all", b["all"]);
      bar("sum of sources", b["sum_of_sources"]);
      if (!b["variance_ratio"].is_null()) {
        ratios +=
            (ratios.empty() ? "" : ", ") + method + " " +
            FixedText(b["variance_ratio"].get<double>(), 3) +
            (b["paired_variance_ratio"].is_null()
                 ? std::string()
                 : " (paired " + FixedText(b["paired_variance_ratio"].get<double>(), 3) + ")");
      }
    }
    if (rows.empty()) continue;
    const json spec = {
        {"width", 620},
        {"height", 260},
        {"data", {{"values", rows}}},
        {"name", "bars"},
        {"mark", {{"type", "bar"}}},
        {"encoding",
         {{"x", {{"field", "source"}, {"type", "nominal"}, {"sort", order}, {"title", "source"}}},
          {"xOffset", {{"field", "method"}, {"type", "nominal"}, {"sort", budget["method_order"]}}},
          {"y", Encoding("rms", "quantitative", "rms " + std::string(QuantityTitle(q)))},
          {"color", {{"field", "method"}, {"type", "nominal"}, {"sort", budget["method_order"]}}},
          {"tooltip", json::array({{{"field", "source"}},
                                   {{"field", "method"}},
                                   {{"field", "rms"}, {"format", ".4g"}},
                                   {{"field", "sigma"}, {"format", ".4g"}}})}}}};
    page.Figure("budget-" + q, std::string("Budget: ") + QuantityTitle(q), spec,
                "rms (" + unit +
                    ") with each noise source alone, with all together and the root of the "
                    "summed mean squares of the single sources; all's variance over the sum of "
                    "the sources' variances: " +
                    (ratios.empty() ? std::string("none") : ratios) + ".");
  }
}

DetectionStats FromJson(const json& d) {
  DetectionStats s;
  s.frames = d["frames"].get<int>();
  s.goi_in_view = d["goi_in_view"].get<int>();
  s.goi_detected = d["goi_detected"].get<int>();
  s.target_in_view = d["target_in_view"].get<int>();
  s.target_detected = d["target_detected"].get<int>();
  s.error_px.count = d["error_px"]["count"].get<int>();
  if (!d["error_px"]["rms"].is_null()) s.error_px.rms = d["error_px"]["rms"].get<double>();
  if (!d["error_max_px"].is_null()) s.error_max_px = d["error_max_px"].get<double>();
  for (const auto& [cause, n] : d["misses"].items()) s.misses[cause] = n.get<int>();
  return s;
}

void DetectionSection(HtmlReport& page, const json& study) {
  std::vector<std::vector<std::string>> table;
  json rates = json::array(), errors = json::array(), misses = json::array();
  std::vector<std::string> order;
  for (const json& p : study["points"]) {
    if (p["detection"].is_null()) continue;
    const std::string name =
        "point " + std::to_string(p["index"].get<int>()) + ": " + PointName(study, p);
    order.push_back(name);
    const json& d = p["detection"];
    table.push_back(DetectionTableRow(name, FromJson(d)));
    for (const char* object : {"goi", "target"}) {
      const json& r = d[std::string(object) + "_detection_rate"];
      if (!r.is_null()) rates.push_back({{"point", name}, {"object", object}, {"rate", r}});
    }
    if (!d["error_px"]["rms"].is_null()) {
      errors.push_back(
          {{"point", name}, {"figure", "rms (per axis)"}, {"px", d["error_px"]["rms"]}});
      errors.push_back({{"point", name}, {"figure", "max (2-D)"}, {"px", d["error_max_px"]}});
    }
    for (const auto& [cause, n] : d["misses"].items()) {
      misses.push_back({{"point", name}, {"cause", cause}, {"count", n}});
    }
  }
  page.Heading("Detection");
  if (table.empty()) {
    page.Paragraph(
        "No rendered point: every point projected the GOI and the target "
        "analytically (synthetic mode), so there is no detector to report on.");
    return;
  }
  page.Paragraph(
      "Rendered points, over every run and frame: detections against the frames in "
      "which the object was in view, |detected - analytic centre| and the misses by "
      "cause (out_of_view not counted).");
  page.Table(DetectionTableHeader(), table);
  auto bars = [&](const char* id, const char* title, const json& rows, const char* y,
                  const char* y_title, const char* group, bool stack, const std::string& caption) {
    if (rows.empty()) {
      page.Paragraph(std::string(title) + ": nothing to show.");
      return;
    }
    json enc = {
        {"x", {{"field", "point"}, {"type", "nominal"}, {"sort", order}, {"title", "point"}}},
        {"y", Encoding(y, "quantitative", y_title)},
        {"color", {{"field", group}, {"type", "nominal"}}},
        {"tooltip", json::array({{{"field", "point"}}, {{"field", group}}, {{"field", y}}})}};
    if (!stack) enc["xOffset"] = {{"field", group}, {"type", "nominal"}};
    page.Figure(id, title,
                {{"width", 620},
                 {"height", 220},
                 {"data", {{"values", rows}}},
                 {"mark", {{"type", "bar"}}},
                 {"encoding", enc}},
                caption);
  };
  bars("detection-rate", "Detection rate", rates, "rate", "detected / in view", "object", false,
       "Per point and object: the frames in which the tag was detected over those in which it "
       "was in view.");
  bars("detection-error", "Detection error", errors, "px", "|detected - analytic|, px", "figure",
       false, "Per point: the rms per axis (u and v pooled) and the largest 2-D error, pixels.");
  bars("detection-misses", "Misses by cause", misses, "count", "sightings", "cause", true,
       "Per point: the sightings in view that gave no measurement, by cause.");
}

// The representative run: its methods' results and its top view.
void TopViewSection(HtmlReport& page, const json& study, const json& first,
                    const RepresentativeRun& run) {
  const TopViewFigures top = TopViewSpecs(run.scenario, run.observations, run.result);
  const std::string which = "Run " + std::to_string(run.run_index) + " of point " +
                            std::to_string(run.point) + " (" + PointName(study, first) + ", " +
                            SourceModeName(run.mode) +
                            "), computed again from the study's seed: the same draws "
                            "as the study's run, so the same estimates.";
  page.Paragraph(which);
  page.Table(MethodTableHeader(run.observations.truth_known),
             MethodTableRows(run.result, run.observations.truth_known));
  AddTopViewFigures(page, top,
                    "North up, east right, metres from geodetic_origin: the UAV's true and "
                    "measured track, the GOI and the target, the UAV at the single shot and each "
                    "method's estimate. " +
                        which);
}

}  // namespace

std::string StudyReportHtml(const json& study, const RepresentativeRun& run) {
  const std::string command = study["command"].get<std::string>();
  const json& scenario = study["scenario"];
  HtmlReport page("geoloc " + command + ": " + scenario["name"].get<std::string>());
  page.Paragraph("Scenario " + scenario["source"].get<std::string>() + " (crc32 " +
                 scenario["crc32"].get<std::string>() + "), " +
                 std::to_string(study["points"].size()) + " point(s) x " +
                 std::to_string(study["runs"].get<int>()) + " runs, seed " +
                 std::to_string(study["seed"].get<std::uint64_t>()) + "; " +
                 study["common_random_numbers"].get<std::string>() + ". geoloc " +
                 study["version"].get<std::string>() + " (" +
                 study["source_revision"].get<std::string>() + ").");
  std::vector<std::vector<std::string>> points;
  for (const json& p : study["points"]) {
    std::string overrides;
    for (const json& o : p["overrides"])
      overrides += (overrides.empty() ? "" : " ") + o.get<std::string>();
    points.push_back({std::to_string(p["index"].get<int>()), PointName(study, p),
                      p["mode"].get<std::string>(), overrides});
  }
  page.Table({"point", command == "budget" ? "source" : "values", "mode", "overrides"}, points);

  page.Heading("Top view of one run");
  const json& first = study["points"][run.point];
  if (!run.failure.empty()) {
    page.Paragraph("Run " + std::to_string(run.run_index) + " of point " +
                   std::to_string(run.point) + " (" + PointName(study, first) +
                   ") gave no result to show: " + run.failure);
  } else {
    TopViewSection(page, study, first, run);
  }

  if (command == "budget" && study.contains("budget")) {
    page.Heading("Error budget");
    std::string absent;
    for (const json& a : study["budget"]["absent"])
      absent += (absent.empty() ? "" : ", ") + a.get<std::string>();
    page.Paragraph(
        "One Monte Carlo per noise source alone, the estimators assuming the whole "
        "noise model at every point; sources not in the scenario: " +
        (absent.empty() ? std::string("none") : absent) + ".");
    BudgetBars(page, study["budget"]);
  } else if (!study["axes"].empty()) {
    page.Heading("Error against the swept value");
    SweepCurves(page, study);
  }
  DetectionSection(page, study);

  page.Heading("Scenario");
  std::string sets;
  for (const json& o : scenario["overrides"])
    sets += (sets.empty() ? "" : " ") + o.get<std::string>();
  page.Paragraph("The scenario every point starts from, after the study's overrides (" +
                 (sets.empty() ? std::string("none") : sets) +
                 "); each point applies its own overrides (above) to it.");
  page.Preformatted(scenario["resolved"].get<std::string>());
  return page.Html();
}

}  // namespace geoloc::harness
