#pragma once
/// @file
/// The pictures of `lpvbox highway` (spec/highway.md "Output"): `scene.svg` / `scene.png`, a top
/// view of the road at one decision time in the style of the paper's Fig. 3, and `viewer.html`,
/// a self-contained page that plays the episode. Every function takes the trajectories.json
/// document of the spec (`trajectories_to_json`, parsed) and nothing else, so the pictures can be
/// drawn again from a saved file.
///
/// The picture: the road from above (travel along +x to the right, y growing downwards as in
/// the spec, lane 0 at the top), solid edge lines and dashed lane markings; for every vehicle
/// with boxes in the chosen prediction set, the predicted **centre-position** boxes [x] x [y]
/// (not inflated by the vehicle's size unless asked), filled semi-transparently with the
/// perceptually ordered colormap *plasma* by the time since the decision (dark violet at t0,
/// yellow at the horizon), later boxes drawn first; the true trajectory of every vehicle over
/// the horizon as a polyline; the vehicles at t0 as rotated 5 m x 2 m rectangles, ego green,
/// target blue, others grey (roles from the document); axes in metres and a time colour bar.
///
/// Uses nlohmann_json in its interface: a consumer that includes this header links
/// nlohmann_json::nlohmann_json itself (lpvbox links it privately).

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lpvbox::highway {

/// What `scene_svg` / `scene_png` draw and at which scale.
struct ScenePictureOptions {
  /// Index of the prediction set (decision time) in "predictions"; the first by default.
  std::size_t prediction = 0;
  /// Picture width [px] (SVG user units and PNG pixels alike), at least 400.
  int width = 1200;
  /// Range of x shown [m]. Default: the vehicles at t0 and their true positions over the
  /// horizon, 10 m of margin on each side, at least 60 m. Boxes beyond it are clipped, and the
  /// picture says so.
  std::optional<std::pair<double, double>> x_range;
  /// Vertical exaggeration (pixels per metre in y over pixels per metre in x). Default: 1 (true
  /// aspect, as in the paper's figure) unless the road would then be under 150 px tall, in which
  /// case the smallest of 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, ... that reaches 150 px. Any value other
  /// than 1 is written on the picture ("y stretched x2").
  std::optional<double> y_stretch;
  /// Draw the boxes of the vehicle's footprint, [x] +- 2.5 m by [y] +- 1 m (the region the
  /// vehicle may occupy while its heading stays small), instead of the boxes of its centre.
  bool inflate_by_vehicle_size = false;
};

/// Where `scene_svg` / `scene_png` put the road: the picture's size and the map from metres to
/// pixels (origin at the top left, y downwards). Lets a caller (or a test) find a vehicle.
struct SceneFrame {
  int width = 0;           ///< picture width [px]
  int height = 0;          ///< picture height [px]
  double x_min = 0.0;      ///< x shown at the left edge of the road area [m]
  double x_max = 0.0;      ///< x shown at the right edge of the road area [m]
  double left = 0.0;       ///< pixel column of x_min
  double top = 0.0;        ///< pixel row of y_top
  double y_top = 0.0;      ///< y shown at the top edge of the road area [m]
  double y_bottom = 0.0;   ///< y shown at the bottom edge of the road area [m]
  double scale_x = 0.0;    ///< pixels per metre along x
  double scale_y = 0.0;    ///< pixels per metre along y (scale_x times the stretch)
  double t0 = 0.0;         ///< decision time of the prediction set drawn [s]

  /// Pixel column of the road coordinate x [m].
  [[nodiscard]] double column(double x) const { return left + (x - x_min) * scale_x; }
  /// Pixel row of the road coordinate y [m].
  [[nodiscard]] double row(double y) const { return top + (y - y_top) * scale_y; }
  /// Vertical exaggeration, scale_y / scale_x.
  [[nodiscard]] double y_stretch() const { return scale_y / scale_x; }
};

/// An 8-bit RGB image, rows from the top, 3 bytes per pixel.
struct RgbImage {
  int width = 0;                    ///< pixels per row
  int height = 0;                   ///< rows
  std::vector<std::uint8_t> pixels; ///< width * height * 3 bytes, R G B

  /// The colour at column `x`, row `y` as 0xRRGGBB (no bounds check beyond an assertion).
  [[nodiscard]] std::uint32_t at(int x, int y) const;
};

/// The frame `scene_svg` and `scene_png` use for `trajectories` with `options`.
/// @throws InputError when the document does not follow spec/highway.md "Output", or
///         `options.prediction` is not an index into "predictions".
[[nodiscard]] SceneFrame scene_frame(const nlohmann::json& trajectories,
                                     const ScenePictureOptions& options = {});

/// The picture as a standalone SVG document (see the file comment for what it shows). Elements
/// carry classes for tools and tests: `lane-edge`, `lane-marking`, `box`, `truth`, `vehicle`,
/// `colorbar`, `colorbar-tick`, `x-tick`, `y-tick`.
/// @throws InputError as scene_frame.
[[nodiscard]] std::string scene_svg(const nlohmann::json& trajectories,
                                    const ScenePictureOptions& options = {});

/// The same picture, rasterised by lpvbox itself (anti-aliased polygons with alpha); the text is
/// drawn with a built-in 5 x 7 bitmap font, so it is plainer than the SVG's but the same words.
/// @throws InputError as scene_frame.
[[nodiscard]] RgbImage scene_image(const nlohmann::json& trajectories,
                                   const ScenePictureOptions& options = {});

/// `scene_image` encoded as a PNG file (libpng), ready to be written as bytes.
/// @throws InputError as scene_frame; InternalError when libpng fails.
[[nodiscard]] std::vector<std::uint8_t> scene_png(const nlohmann::json& trajectories,
                                                  const ScenePictureOptions& options = {});

/// One self-contained HTML page (inline CSS and JavaScript, the document embedded, no network
/// access, no external fonts) that plays the episode on a canvas: the road, the vehicles at the
/// slider's time, the boxes of the prediction made at the most recent decision time, a
/// play/pause button and a time slider. `viewer.html#t=2.5` opens at t = 2.5 s; `#selftest` moves
/// the slider by script and records whether the picture changed. The page writes its state on
/// `<body>`: `data-errors`, `data-time`, `data-prediction-t0`, `data-vehicles-drawn`,
/// `data-boxes-drawn`, `data-canvas-hash` and, in self-test mode, `data-selftest` ("pass" or
/// "fail"). Source: src/highway/output/viewer_template.html.
/// @throws InputError when the document has no "truth" with "t" and "states".
[[nodiscard]] std::string viewer_html(const nlohmann::json& trajectories);

/// Writes DIR/scene.svg, DIR/scene.png and DIR/viewer.html atomically
/// (io::write_file_atomically); DIR must exist.
/// @throws InputError as scene_frame, or naming a file that cannot be written.
void write_scene_pictures(const std::filesystem::path& directory,
                          const nlohmann::json& trajectories,
                          const ScenePictureOptions& options = {});

}  // namespace lpvbox::highway
