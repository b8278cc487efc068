#pragma once
// Text for an SVG document (the prediction plots and the highway's scene.svg): user text such
// as state and scenario names must not break the markup.

#include <string>
#include <string_view>

namespace lpvbox::detail {

/// `text` with the five XML special characters as entities (valid in element text and in
/// attribute values of either quote), and without the control characters that XML 1.0 forbids
/// (all below 0x20 except tab and newline; carriage return too, which a parser would normalise).
inline std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') break;
        out += c;
    }
  }
  return out;
}

}  // namespace lpvbox::detail
