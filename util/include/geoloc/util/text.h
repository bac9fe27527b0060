#pragma once
// Text helpers shared by every layer: readers, printers and outputs.
#include <string>

namespace geoloc::util {

// `s` without its leading and trailing spaces and tabs.
std::string Trim(const std::string& s);

// Escapes & < > " ' for XML (and HTML) text and attribute values; control
// characters XML 1.0 cannot carry (any below 0x20 but tab, LF, CR) become '?'.
std::string XmlEscape(const std::string& text);

}  // namespace geoloc::util
