// scene.png: the primitives of scene_layout.hpp rasterised here (no drawing library: Debian's
// libpng only encodes). Polygons are filled with exact horizontal coverage on 5 sub-scanlines
// per pixel (anti-aliased edges), blended with their alpha in sRGB as SVG renderers do; lines are
// quads per segment; text uses a built-in 5 x 7 bitmap font (with one descender row) scaled 2x.
#include "scene_layout.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/output/scene_picture.hpp>

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace lpvbox::highway {

namespace {

using scene::Point;
using scene::Rgb;

// ASCII 32 to 126, 5 columns x 8 rows each ('#' lit), rows separated by spaces; rows 0-6 sit
// on the baseline, row 7 is the descender.
constexpr std::array<std::string_view, 95> kFont{{
    "..... ..... ..... ..... ..... ..... ..... .....",  // space
    "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.. .....",  // !
    ".#.#. .#.#. ..... ..... ..... ..... ..... .....",  // "
    ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#. .....",  // #
    "..#.. .#### #.#.. .###. ..#.# ####. ..#.. .....",  // $
    "##... ##..# ...#. ..#.. .#... #..## ...## .....",  // %
    ".##.. #..#. #.#.. .#... #.#.# #..#. .##.# .....",  // &
    "..#.. ..#.. ..... ..... ..... ..... ..... .....",  // '
    "...#. ..#.. .#... .#... .#... ..#.. ...#. .....",  // (
    ".#... ..#.. ...#. ...#. ...#. ..#.. .#... .....",  // )
    "..... ..#.. #.#.# .###. #.#.# ..#.. ..... .....",  // *
    "..... ..#.. ..#.. ##### ..#.. ..#.. ..... .....",  // +
    "..... ..... ..... ..... ..... .##.. ..#.. .#...",  // ,
    "..... ..... ..... ##### ..... ..... ..... .....",  // -
    "..... ..... ..... ..... ..... .##.. .##.. .....",  // .
    "....# ...#. ...#. ..#.. .#... .#... #.... .....",  // /
    ".###. #...# #..## #.#.# ##..# #...# .###. .....",  // 0
    "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // 1
    ".###. #...# ....# ...#. ..#.. .#... ##### .....",  // 2
    "##### ...#. ..#.. ...#. ....# #...# .###. .....",  // 3
    "...#. ..##. .#.#. #..#. ##### ...#. ...#. .....",  // 4
    "##### #.... ####. ....# ....# #...# .###. .....",  // 5
    "..##. .#... #.... ####. #...# #...# .###. .....",  // 6
    "##### ....# ...#. ..#.. .#... .#... .#... .....",  // 7
    ".###. #...# #...# .###. #...# #...# .###. .....",  // 8
    ".###. #...# #...# .#### ....# ...#. .##.. .....",  // 9
    "..... .##.. .##.. ..... .##.. .##.. ..... .....",  // :
    "..... .##.. .##.. ..... .##.. ..#.. .#... .....",  // ;
    "...#. ..#.. .#... #.... .#... ..#.. ...#. .....",  // <
    "..... ..... ##### ..... ##### ..... ..... .....",  // =
    ".#... ..#.. ...#. ....# ...#. ..#.. .#... .....",  // >
    ".###. #...# ....# ...#. ..#.. ..... ..#.. .....",  // ?
    ".###. #...# ....# .##.# #.#.# #.#.# .###. .....",  // @
    ".###. #...# #...# ##### #...# #...# #...# .....",  // A
    "####. #...# #...# ####. #...# #...# ####. .....",  // B
    ".###. #...# #.... #.... #.... #...# .###. .....",  // C
    "###.. #..#. #...# #...# #...# #..#. ###.. .....",  // D
    "##### #.... #.... ####. #.... #.... ##### .....",  // E
    "##### #.... #.... ####. #.... #.... #.... .....",  // F
    ".###. #...# #.... #.### #...# #...# .#### .....",  // G
    "#...# #...# #...# ##### #...# #...# #...# .....",  // H
    ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // I
    "..### ...#. ...#. ...#. ...#. #..#. .##.. .....",  // J
    "#...# #..#. #.#.. ##... #.#.. #..#. #...# .....",  // K
    "#.... #.... #.... #.... #.... #.... ##### .....",  // L
    "#...# ##.## #.#.# #.#.# #...# #...# #...# .....",  // M
    "#...# #...# ##..# #.#.# #..## #...# #...# .....",  // N
    ".###. #...# #...# #...# #...# #...# .###. .....",  // O
    "####. #...# #...# ####. #.... #.... #.... .....",  // P
    ".###. #...# #...# #...# #.#.# #..#. .##.# .....",  // Q
    "####. #...# #...# ####. #.#.. #..#. #...# .....",  // R
    ".#### #.... #.... .###. ....# ....# ####. .....",  // S
    "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",  // T
    "#...# #...# #...# #...# #...# #...# .###. .....",  // U
    "#...# #...# #...# #...# #...# .#.#. ..#.. .....",  // V
    "#...# #...# #...# #.#.# #.#.# #.#.# .#.#. .....",  // W
    "#...# #...# .#.#. ..#.. .#.#. #...# #...# .....",  // X
    "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.. .....",  // Y
    "##### ....# ...#. ..#.. .#... #.... ##### .....",  // Z
    ".###. .#... .#... .#... .#... .#... .###. .....",  // [
    "#.... .#... .#... ..#.. ...#. ...#. ....# .....",  // backslash
    ".###. ...#. ...#. ...#. ...#. ...#. .###. .....",  // ]
    "..#.. .#.#. #...# ..... ..... ..... ..... .....",  // ^
    "..... ..... ..... ..... ..... ..... ##### .....",  // _
    ".#... ..#.. ..... ..... ..... ..... ..... .....",  // `
    "..... ..... .###. ....# .#### #...# .#### .....",  // a
    "#.... #.... #.##. ##..# #...# #...# ####. .....",  // b
    "..... ..... .###. #.... #.... #...# .###. .....",  // c
    "....# ....# .##.# #..## #...# #...# .#### .....",  // d
    "..... ..... .###. #...# ##### #.... .###. .....",  // e
    "..##. .#..# .#... ###.. .#... .#... .#... .....",  // f
    "..... ..... .#### #...# #...# .#### ....# .###.",  // g
    "#.... #.... #.##. ##..# #...# #...# #...# .....",  // h
    "..#.. ..... .##.. ..#.. ..#.. ..#.. .###. .....",  // i
    "...#. ..... ..##. ...#. ...#. ...#. #..#. .##..",  // j
    "#.... #.... #..#. #.#.. ##... #.#.. #..#. .....",  // k
    ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // l
    "..... ..... ##.#. #.#.# #.#.# #...# #...# .....",  // m
    "..... ..... #.##. ##..# #...# #...# #...# .....",  // n
    "..... ..... .###. #...# #...# #...# .###. .....",  // o
    "..... ..... ####. #...# #...# ####. #.... #....",  // p
    "..... ..... .##.# #..## #...# .#### ....# ....#",  // q
    "..... ..... #.##. ##..# #.... #.... #.... .....",  // r
    "..... ..... .###. #.... .###. ....# ####. .....",  // s
    ".#... .#... ###.. .#... .#... .#..# ..##. .....",  // t
    "..... ..... #...# #...# #...# #..## .##.# .....",  // u
    "..... ..... #...# #...# #...# .#.#. ..#.. .....",  // v
    "..... ..... #...# #...# #.#.# #.#.# .#.#. .....",  // w
    "..... ..... #...# .#.#. ..#.. .#.#. #...# .....",  // x
    "..... ..... #...# #...# #...# .#### ....# .###.",  // y
    "..... ..... ##### ...#. ..#.. .#... ##### .....",  // z
    "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#. .....",  // {
    "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",  // |
    ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#... .....",  // }
    "..... ..... .#... #.#.# ...#. ..... ..... .....",  // ~
}};

constexpr int kGlyphWidth = 5;
constexpr int kGlyphRows = 8;
constexpr int kBaselineRow = 7;  // rows above the baseline
constexpr int kSubScanlines = 5;

class Raster {
 public:
  Raster(int width, int height, Rgb background)
      : width_(width), height_(height), rgb_(static_cast<std::size_t>(width) * height * 3) {
    for (std::size_t i = 0; i < rgb_.size(); i += 3) {
      rgb_[i] = background.r / 255.0f;
      rgb_[i + 1] = background.g / 255.0f;
      rgb_[i + 2] = background.b / 255.0f;
    }
    coverage_.resize(static_cast<std::size_t>(width) + 2);
  }

  void set_clip(const std::array<double, 4>* clip) {
    clip_ = clip != nullptr ? *clip
                            : std::array<double, 4>{0.0, 0.0, static_cast<double>(width_),
                                                    static_cast<double>(height_)};
    clip_[0] = std::max(clip_[0], 0.0);
    clip_[1] = std::max(clip_[1], 0.0);
    clip_[2] = std::min(clip_[2], static_cast<double>(width_));
    clip_[3] = std::min(clip_[3], static_cast<double>(height_));
  }

  /// Fills a simple polygon (even-odd rule) with `colour` at `alpha`.
  void fill(const std::vector<Point>& polygon, Rgb colour, double alpha) {
    if (polygon.size() < 3) return;
    double y_lo = clip_[3];
    double y_hi = clip_[1];
    for (const Point& p : polygon) {
      y_lo = std::min(y_lo, p.y);
      y_hi = std::max(y_hi, p.y);
    }
    y_lo = std::max(y_lo, clip_[1]);
    y_hi = std::min(y_hi, clip_[3]);
    if (!(y_lo < y_hi)) return;
    const int row_first = static_cast<int>(std::floor(y_lo));
    const int row_last = std::min(height_ - 1, static_cast<int>(std::ceil(y_hi)));
    std::vector<double> crossings;
    for (int row = row_first; row <= row_last; ++row) {
      int touched_lo = width_;
      int touched_hi = -1;
      for (int sub = 0; sub < kSubScanlines; ++sub) {
        const double yc = row + (sub + 0.5) / kSubScanlines;
        if (yc < clip_[1] || yc >= clip_[3]) continue;
        crossings.clear();
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          const Point& a = polygon[i];
          const Point& b = polygon[(i + 1) % polygon.size()];
          if ((a.y <= yc && yc < b.y) || (b.y <= yc && yc < a.y)) {
            crossings.push_back(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
          }
        }
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
          const double l = std::max(crossings[i], clip_[0]);
          const double r = std::min(crossings[i + 1], clip_[2]);
          if (!(l < r)) continue;
          const int first = static_cast<int>(std::floor(l));
          const int last = std::min(width_ - 1, static_cast<int>(std::ceil(r)) - 1);
          for (int x = first; x <= last; ++x) {
            const double overlap = std::min(r, x + 1.0) - std::max(l, static_cast<double>(x));
            if (overlap > 0.0) coverage_[static_cast<std::size_t>(x)] += overlap / kSubScanlines;
          }
          touched_lo = std::min(touched_lo, first);
          touched_hi = std::max(touched_hi, last);
        }
      }
      for (int x = touched_lo; x <= touched_hi; ++x) {
        double& c = coverage_[static_cast<std::size_t>(x)];
        blend(x, row, colour, alpha * std::min(c, 1.0));
        c = 0.0;
      }
    }
  }

  /// A polyline of `width` px: one quad per segment, extended by half the width at both ends so
  /// that consecutive segments join without gaps (the lines here are opaque).
  void stroke(const std::vector<Point>& points, Rgb colour, double width) {
    const double half = 0.5 * width;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) segment(points[i], points[i + 1], half, colour);
  }

  /// A dashed polyline, the pattern as SVG's stroke-dasharray / stroke-dashoffset: dash k covers
  /// the distances [k (on + off) - offset, k (on + off) - offset + on] along the line.
  void dashed(const std::vector<Point>& points, Rgb colour, double width, double on, double off,
              double offset) {
    const double period = on + off;
    double travelled = 0.0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const Point a = points[i];
      const Point b = points[i + 1];
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      if (length <= 0.0) continue;
      const auto at = [&](double u) {
        return Point{a.x + (b.x - a.x) * u / length, a.y + (b.y - a.y) * u / length};
      };
      const auto first = static_cast<long>(std::floor((travelled + offset) / period));
      const auto last = static_cast<long>(std::ceil((travelled + length + offset) / period));
      for (long k = first; k <= last; ++k) {
        const double start = static_cast<double>(k) * period - offset - travelled;
        const double s = std::max(0.0, start);
        const double e = std::min(length, start + on);
        if (s < e) segment_butt(at(s), at(e), 0.5 * width, colour);
      }
      travelled += length;
    }
  }

  void text(const scene::Text& t) {
    constexpr int scale = 2;
    const int advance = (kGlyphWidth + 1) * scale;
    const int width = static_cast<int>(t.text.size()) * advance - scale;
    double x = t.at.x;
    if (t.anchor == scene::Anchor::middle) x -= 0.5 * width;
    if (t.anchor == scene::Anchor::end) x -= width;
    const int left = static_cast<int>(std::lround(x));
    const int top = static_cast<int>(std::lround(t.at.y)) - kBaselineRow * scale;
    for (std::size_t i = 0; i < t.text.size(); ++i) {
      const auto code = static_cast<unsigned char>(t.text[i]);
      const std::string_view glyph = kFont[(code >= 32 && code <= 126) ? code - 32 : '?' - 32];
      for (int row = 0; row < kGlyphRows; ++row) {
        for (int column = 0; column < kGlyphWidth; ++column) {
          if (glyph[static_cast<std::size_t>(row * (kGlyphWidth + 1) + column)] != '#') continue;
          const int px = left + static_cast<int>(i) * advance + column * scale;
          const int py = top + row * scale;
          for (int dy = 0; dy < scale; ++dy) {
            for (int dx = 0; dx < scale; ++dx) blend(px + dx, py + dy, t.colour, 1.0);
          }
        }
      }
    }
  }

  [[nodiscard]] RgbImage image() const {
    RgbImage out;
    out.width = width_;
    out.height = height_;
    out.pixels.resize(rgb_.size());
    for (std::size_t i = 0; i < rgb_.size(); ++i) {
      out.pixels[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb_[i], 0.0f, 1.0f) * 255.0f));
    }
    return out;
  }

 private:
  void blend(int x, int y, Rgb colour, double alpha) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_ || alpha <= 0.0) return;
    float* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
    const auto a = static_cast<float>(alpha);
    p[0] += a * (colour.r / 255.0f - p[0]);
    p[1] += a * (colour.g / 255.0f - p[1]);
    p[2] += a * (colour.b / 255.0f - p[2]);
  }

  void quad(Point a, Point b, double half, double extend, Rgb colour) {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (length <= 0.0) return;
    const double ux = (b.x - a.x) / length;
    const double uy = (b.y - a.y) / length;
    const double nx = -uy * half;
    const double ny = ux * half;
    a = {a.x - ux * extend, a.y - uy * extend};
    b = {b.x + ux * extend, b.y + uy * extend};
    fill({{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}},
         colour, 1.0);
  }

  void segment(Point a, Point b, double half, Rgb colour) { quad(a, b, half, half, colour); }
  void segment_butt(Point a, Point b, double half, Rgb colour) { quad(a, b, half, 0.0, colour); }

  int width_;
  int height_;
  std::vector<float> rgb_;
  std::vector<double> coverage_;
  std::array<double, 4> clip_{};
};

}  // namespace

RgbImage scene_image(const nlohmann::json& trajectories, const ScenePictureOptions& options) {
  const scene::Picture picture = scene::build_picture(trajectories, options);
  Raster raster(picture.frame.width, picture.frame.height, picture.background);
  for (const scene::Item& item : picture.items) {
    switch (item.type) {
      case scene::Item::Type::fill:
        raster.set_clip(item.fill.clip ? &picture.clip_rect : nullptr);
        raster.fill(item.fill.points, item.fill.colour, item.fill.alpha);
        if (item.fill.stroke) {
          std::vector<Point> loop = item.fill.points;
          loop.push_back(loop.front());
          raster.stroke(loop, item.fill.stroke_colour, 1.0);
        }
        break;
      case scene::Item::Type::line:
        raster.set_clip(item.line.clip ? &picture.clip_rect : nullptr);
        if (item.line.dash_on > 0.0) {
          raster.dashed(item.line.points, item.line.colour, item.line.width, item.line.dash_on,
                        item.line.dash_off, item.line.dash_offset);
        } else {
          raster.stroke(item.line.points, item.line.colour, item.line.width);
        }
        break;
      case scene::Item::Type::text:
        raster.set_clip(nullptr);
        raster.text(item.text);
        break;
    }
  }
  return raster.image();
}

std::vector<std::uint8_t> scene_png(const nlohmann::json& trajectories,
                                    const ScenePictureOptions& options) {
  const RgbImage image = scene_image(trajectories, options);
  // libpng's simplified API: no setjmp/longjmp in our code.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  const auto stride = static_cast<png_int_32>(image.width * 3);
  if (png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), stride, nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InternalError("scene.png: libpng: " + message);
  }
  std::vector<std::uint8_t> bytes(size);
  if (png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(), stride, nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InternalError("scene.png: libpng: " + message);
  }
  bytes.resize(size);
  return bytes;
}

}  // namespace lpvbox::highway
