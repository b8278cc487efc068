// render_scene TRAJECTORIES.json OUTPUT_DIR [PREDICTION]: writes scene.svg, scene.png and
// viewer.html of a trajectories.json document (spec/highway.md "Output") with
// lpvbox::highway::write_scene_pictures. Used by test_viewer_chromium.sh, and to look at the
// pictures of a saved episode.
#include <lpvbox/highway/output/scene_picture.hpp>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: render_scene TRAJECTORIES.json OUTPUT_DIR [PREDICTION]\n";
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) {
      std::cerr << "render_scene: " << argv[1] << ": cannot be read\n";
      return 2;
    }
    const nlohmann::json document = nlohmann::json::parse(in);
    lpvbox::highway::ScenePictureOptions options;
    if (argc == 4) options.prediction = static_cast<std::size_t>(std::stoul(argv[3]));
    std::filesystem::create_directories(argv[2]);
    lpvbox::highway::write_scene_pictures(argv[2], document, options);
  } catch (const std::exception& error) {
    std::cerr << "render_scene: " << error.what() << "\n";
    return 2;
  }
  return 0;
}
