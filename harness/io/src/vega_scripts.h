#pragma once
// The JavaScript every report.html inlines: Vega, Vega-Lite and vega-embed,
// pinned in web/package.json and embedded into the binary at build time
// (cmake/EmbedScripts.cmake), so a report works offline and an installed
// geoloc needs no data file to write one.
#include <string>
#include <vector>

namespace geoloc::harness {

struct EmbeddedScript {
  const char* package;  // the npm package ("vega")
  const char* version;  // its version, from its package.json
  const char* source;   // build/<package>.min.js, without its sourceMappingURL comment
};

// In load order: vega, vega-lite, vega-embed (each needs the ones before).
const std::vector<EmbeddedScript>& VegaScripts();

}  // namespace geoloc::harness
