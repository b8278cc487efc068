#pragma once
// The picture of scene_picture.hpp as a list of primitives in pixel coordinates, built once and
// drawn by two back ends (scene_svg.cpp, scene_png.cpp), so that the SVG and the PNG cannot
// disagree on what they show.

#include <lpvbox/highway/output/scene_picture.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lpvbox::highway::scene {

/// An sRGB colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

/// "#rrggbb".
[[nodiscard]] std::string hex(Rgb colour);

/// The matplotlib colormap plasma at s in [0, 1] (clamped), interpolated linearly in sRGB
/// between 11 samples: perceptually ordered, dark violet to yellow, no green (the ego's colour).
[[nodiscard]] Rgb plasma(double s);

/// A point in pixels (origin top left, y downwards).
struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// A filled polygon, optionally outlined.
struct Fill {
  std::vector<Point> points;
  Rgb colour;
  double alpha = 1.0;
  bool stroke = false;       ///< outline it with `stroke_colour`, 1 px
  Rgb stroke_colour;
  bool clip = false;         ///< clip to the road area
  std::string kind;          ///< the SVG class
};

/// An open polyline of constant width, optionally dashed.
struct Line {
  std::vector<Point> points;
  Rgb colour;
  double width = 1.0;
  double dash_on = 0.0;      ///< dash length [px]; 0: solid
  double dash_off = 0.0;     ///< gap length [px]
  double dash_offset = 0.0;  ///< where the pattern starts, as SVG's stroke-dashoffset
  bool clip = false;
  std::string kind;
};

/// Where a text's position lies on its baseline.
enum class Anchor { start, middle, end };

/// One line of text; `at` is on its baseline.
struct Text {
  Point at;
  std::string text;
  double size = 12.0;        ///< font size [px]
  Anchor anchor = Anchor::start;
  Rgb colour;
  std::string kind;
};

/// One primitive; drawn in the order of the list.
struct Item {
  enum class Type { fill, line, text } type = Type::fill;
  Fill fill;
  Line line;
  Text text;
};

/// Everything to draw.
struct Picture {
  SceneFrame frame;
  Rgb background;
  /// The road area in pixels (left, top, right, bottom), the clip of items with `clip`.
  std::array<double, 4> clip_rect{};
  std::vector<Item> items;
};

/// Builds the picture of `trajectories` (see scene_picture.hpp).
/// @throws InputError when the document does not follow spec/highway.md "Output".
[[nodiscard]] Picture build_picture(const nlohmann::json& trajectories,
                                    const ScenePictureOptions& options);

}  // namespace lpvbox::highway::scene
