// viewer.html: src/highway/output/viewer_template.html (embedded at build time by
// cmake/LpvboxEmbedText.cmake) with the trajectories.json document spliced in; and
// write_scene_pictures, the three picture files of `lpvbox highway`.
#include <lpvbox/errors.hpp>
#include <lpvbox/highway/output/scene_picture.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace lpvbox::highway {

namespace detail {
extern const char kViewerTemplate[];  // generated from viewer_template.html
}  // namespace detail

namespace {

constexpr std::string_view kPlaceholder = "@LPVBOX_TRAJECTORIES@";

/// The document as text that is safe inside <script type="application/json">: '<', '>' and '&'
/// can only occur inside JSON strings (nlohmann writes nothing else with them), where \u003c
/// and friends mean the same, so no "</script>" or "<!--" can end the element early.
std::string script_safe_json(const nlohmann::json& document) {
  const std::string text = document.dump();
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string viewer_html(const nlohmann::json& trajectories) {
  // The page needs the truth to draw anything; the rest it reads with defaults.
  const auto truth = trajectories.is_object() ? trajectories.find("truth") : trajectories.end();
  if (!trajectories.is_object() || truth == trajectories.end() || !truth->is_object() ||
      !truth->contains("t") || !(*truth)["t"].is_array() || (*truth)["t"].empty() ||
      !truth->contains("states") || !(*truth)["states"].is_object()) {
    throw InputError("trajectories: /truth: expected {\"t\": [...], \"states\": {...}} with at least "
                     "one time, for viewer.html");
  }
  for (const char* key : {"dt", "horizon", "lanes"}) {
    if (!trajectories.contains(key) || !trajectories[key].is_number() ||
        !(trajectories[key].get<double>() > 0.0)) {
      throw InputError(std::string("trajectories: /") + key +
                       ": expected a positive number, for viewer.html");
    }
  }
  std::string page = detail::kViewerTemplate;
  const std::size_t at = page.find(kPlaceholder);
  LPVBOX_DEMAND(at != std::string::npos);
  page.replace(at, kPlaceholder.size(), script_safe_json(trajectories));
  return page;
}

void write_scene_pictures(const std::filesystem::path& directory, const nlohmann::json& trajectories,
                          const ScenePictureOptions& options) {
  // Everything is built before anything is written: a bad document leaves no partial output.
  const std::string svg = scene_svg(trajectories, options);
  const std::vector<std::uint8_t> png = scene_png(trajectories, options);
  const std::string html = viewer_html(trajectories);
  io::write_file_atomically(directory / "scene.svg", svg);
  io::write_file_atomically(
      directory / "scene.png",
      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  io::write_file_atomically(directory / "viewer.html", html);
}

}  // namespace lpvbox::highway
