#pragma once
// A self-contained HTML report (report.html): one file that works offline.
// Plots are Vega-Lite specs drawn by Vega's SVG renderer; the three
// libraries (Vega, Vega-Lite, vega-embed, pinned in web/package.json) are
// inlined from the binary, and the page's Content-Security-Policy lets it
// load nothing (default-src 'none'; images only as data: URIs). Everything
// that comes from input is escaped: text as HTML, specs as JSON whose '<',
// '>' and '&' are \u escapes, so a "</script>" in a scenario's name or text
// cannot end an element.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace geoloc::harness {

// Text as HTML character data or a quoted attribute value (& < > " ').
std::string HtmlEscape(const std::string& text);

// JSON text safe inside a <script> element: '<', '>' and '&' (which JSON
// holds only inside strings) become \u003c, \u003e, \u0026; JSON.parse reads
// back the same value. Invalid UTF-8 is replaced (U+FFFD).
std::string ScriptSafeJson(const nlohmann::json& value);

// The page, built in order: headings, paragraphs, tables, figures and
// preformatted text.
class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void Heading(const std::string& text);    // a section (h2)
  void Paragraph(const std::string& text);  // escaped
  // `rows` of the header's width (shorter rows are padded, longer ones cut).
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  // A Vega-Lite spec with its data inline. `id`: letters, digits and '-'
  // (anything else becomes '-'); the figure is <figure id="ID"> holding
  // <div class="plot">, where the SVG goes. A repeated id gets a suffix.
  void Figure(const std::string& id, const std::string& title, const nlohmann::json& spec,
              const std::string& caption);
  void Preformatted(const std::string& text);  // escaped, in <pre>

  int figures() const { return static_cast<int>(figure_ids_.size()); }
  // The whole page. The same calls give the same bytes.
  std::string Html() const;

 private:
  std::string title_;
  std::string body_;
  std::vector<std::string> figure_ids_;
};

}  // namespace geoloc::harness
