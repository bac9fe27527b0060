#include "geoloc/harness/io/html_report.h"

#include <algorithm>

#include "geoloc/util/text.h"
#include "vega_scripts.h"

namespace geoloc::harness {

// HTML5 reads XML's five predefined entities (&apos; included), so the
// page and the KML/CoT exports share one escaping (geo_exports.h).
std::string HtmlEscape(const std::string& text) { return util::XmlEscape(text); }

std::string ScriptSafeJson(const nlohmann::json& value) {
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        out += c;
    }
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::Heading(const std::string& text) {
  body_ += "<h2>" + HtmlEscape(text) + "</h2>\n";
}

void HtmlReport::Paragraph(const std::string& text) {
  body_ += "<p>" + HtmlEscape(text) + "</p>\n";
}

void HtmlReport::Table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table>\n<tr>";
  for (const std::string& h : header) body_ += "<th>" + HtmlEscape(h) + "</th>";
  body_ += "</tr>\n";
  for (const std::vector<std::string>& row : rows) {
    body_ += "<tr>";
    for (size_t i = 0; i < header.size(); ++i) {
      body_ += "<td>" + (i < row.size() ? HtmlEscape(row[i]) : std::string()) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::Figure(const std::string& id, const std::string& title, const nlohmann::json& spec,
                        const std::string& caption) {
  std::string safe = id.empty() ? "figure" : id;
  for (char& c : safe) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!ok) c = '-';
  }
  const std::string base = safe;
  for (int n = 2; std::find(figure_ids_.begin(), figure_ids_.end(), safe) != figure_ids_.end();
       ++n) {
    safe = base + "-" + std::to_string(n);
  }
  figure_ids_.push_back(safe);
  body_ += "<figure id=\"" + safe + "\">\n<h3>" + HtmlEscape(title) +
           "</h3>\n<div class=\"plot\"></div>\n<figcaption>" + HtmlEscape(caption) +
           "</figcaption>\n<script type=\"application/json\" class=\"spec\">" +
           ScriptSafeJson(spec) + "</script>\n</figure>\n";
}

void HtmlReport::Preformatted(const std::string& text) {
  body_ += "<pre>" + HtmlEscape(text) + "</pre>\n";
}

std::string HtmlReport::Html() const {
  std::string credits;
  for (const EmbeddedScript& s : VegaScripts()) {
    credits += std::string(credits.empty() ? "" : ", ") + s.package + " " + s.version;
  }
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      // Offline by construction: the page may load nothing; Vega compiles
      // its expressions with Function() (unsafe-eval), images are data: URIs.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "script-src 'unsafe-inline' 'unsafe-eval'; style-src 'unsafe-inline'; img-src data:\">\n"
      "<title>" +
      HtmlEscape(title_) +
      "</title>\n<style>\n"
      "body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }\n"
      "table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }\n"
      "th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }\n"
      "th { background: #eee; }\n"
      "figure { margin: 1em 0; padding: 0.5em; border: 1px solid #ddd; }\n"
      "figure h3 { margin: 0 0 0.3em 0; font-size: 1em; }\n"
      "figcaption { font-size: 0.85em; color: #444; }\n"
      "pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.8em; }\n"
      "</style>\n</head>\n<body>\n<h1>" +
      HtmlEscape(title_) + "</h1>\n" + body_ +
      "<p class=\"credits\">Plots: " + HtmlEscape(credits) + " (BSD-3-Clause), inlined.</p>\n";
  for (const EmbeddedScript& s : VegaScripts()) {
    page += "<script>" + std::string(s.source) + "</script>\n";
  }
  // Each figure's spec is parsed from its JSON element (never evaluated as
  // script) and drawn as SVG; a failure is shown in the figure and logged.
  page +=
      "<script>\n"
      "for (const figure of document.querySelectorAll('figure')) {\n"
      "  const plot = figure.querySelector('div.plot');\n"
      "  const spec = JSON.parse(figure.querySelector('script.spec').textContent);\n"
      "  vegaEmbed(plot, spec, {renderer: 'svg', actions: false, mode: 'vega-lite'})\n"
      "    .catch((e) => { plot.textContent = 'plot failed: ' + e; console.error(e); });\n"
      "}\n"
      "</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace geoloc::harness
