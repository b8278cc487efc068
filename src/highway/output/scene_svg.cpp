// scene.svg: the primitives of scene_layout.hpp as SVG elements.
#include "scene_layout.hpp"

#include "../../io/xml_escape.hpp"

#include <lpvbox/highway/output/scene_picture.hpp>

#include <cstdio>
#include <string>

namespace lpvbox::highway {

namespace {

std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

std::string points(const std::vector<scene::Point>& list) {
  std::string out;
  for (const scene::Point& p : list) {
    if (!out.empty()) out += ' ';
    out += num(p.x) + "," + num(p.y);
  }
  return out;
}

std::string opacity(const char* attribute, double alpha) {
  return alpha < 1.0 ? std::string(" ") + attribute + "=\"" + num(alpha) + "\"" : std::string();
}

}  // namespace

std::string scene_svg(const nlohmann::json& trajectories, const ScenePictureOptions& options) {
  const scene::Picture picture = scene::build_picture(trajectories, options);
  const SceneFrame& frame = picture.frame;
  const auto& clip = picture.clip_rect;
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(frame.width) +
         "\" height=\"" + std::to_string(frame.height) + "\" viewBox=\"0 0 " +
         std::to_string(frame.width) + " " + std::to_string(frame.height) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  out += "<defs><clipPath id=\"road-area\"><rect x=\"" + num(clip[0]) + "\" y=\"" + num(clip[1]) +
         "\" width=\"" + num(clip[2] - clip[0]) + "\" height=\"" + num(clip[3] - clip[1]) +
         "\"/></clipPath></defs>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"" + scene::hex(picture.background) + "\"/>\n";
  for (const scene::Item& item : picture.items) {
    switch (item.type) {
      case scene::Item::Type::fill: {
        const scene::Fill& f = item.fill;
        out += "<polygon class=\"" + f.kind + "\" points=\"" + points(f.points) + "\" fill=\"" +
               scene::hex(f.colour) + "\"" + opacity("fill-opacity", f.alpha);
        if (f.stroke) out += " stroke=\"" + scene::hex(f.stroke_colour) + "\" stroke-width=\"1\"";
        if (f.clip) out += " clip-path=\"url(#road-area)\"";
        out += "/>\n";
        break;
      }
      case scene::Item::Type::line: {
        const scene::Line& l = item.line;
        out += "<polyline class=\"" + l.kind + "\" points=\"" + points(l.points) +
               "\" fill=\"none\" stroke=\"" + scene::hex(l.colour) + "\" stroke-width=\"" +
               num(l.width) + "\" stroke-linejoin=\"round\"";
        if (l.dash_on > 0.0) {
          out += " stroke-dasharray=\"" + num(l.dash_on) + " " + num(l.dash_off) +
                 "\" stroke-dashoffset=\"" + num(l.dash_offset) + "\"";
        }
        if (l.clip) out += " clip-path=\"url(#road-area)\"";
        out += "/>\n";
        break;
      }
      case scene::Item::Type::text: {
        const scene::Text& t = item.text;
        const char* anchor = t.anchor == scene::Anchor::start    ? "start"
                             : t.anchor == scene::Anchor::middle ? "middle"
                                                                 : "end";
        out += "<text class=\"" + t.kind + "\" x=\"" + num(t.at.x) + "\" y=\"" + num(t.at.y) +
               "\" font-size=\"" + num(t.size) + "\" text-anchor=\"" + anchor + "\" fill=\"" +
               scene::hex(t.colour) + "\">" + lpvbox::detail::escape_xml(t.text) + "</text>\n";
        break;
      }
    }
  }
  out += "</svg>\n";
  return out;
}

}  // namespace lpvbox::highway
