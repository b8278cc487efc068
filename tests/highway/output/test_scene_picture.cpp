// The pictures of `lpvbox highway` (scene_picture.hpp) on tests/highway/data/scene_fixture.json:
// 3 lanes, ego (id 0, lane 1), target (id 1, lane 2 changing to lane 1), other (id 2, lane 0);
// 3 s of truth at 1/15 s; two prediction sets (t0 = 0, 1 s) of 31 boxes for vehicles 1 and 2.
#include <lpvbox/errors.hpp>
#include <lpvbox/highway/output/scene_picture.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <png.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace lpvbox::highway {
namespace {

nlohmann::json fixture() {
  std::ifstream in(std::string(LPVBOX_SOURCE_DIR) + "/tests/highway/data/scene_fixture.json");
  EXPECT_TRUE(in.good());
  return nlohmann::json::parse(in);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// Whether every element of `xml` is closed in order (a small check, not a parser); returns the
/// first problem or "".
std::string unbalanced_tag(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t roots = 0;
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(at);
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (open.empty()) ++roots;
    if (tag.back() != '/') open.push_back(name);
  }
  if (!open.empty()) return "<" + open.back() + "> not closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

/// The `fill` of the element with class `kind` whose tag contains `fill="..."`, all of them.
/// A plain scan, not std::regex: GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s
/// regex compiler in the sanitizer build.
std::vector<std::string> fills_of(const std::string& svg, const std::string& kind) {
  std::vector<std::string> out;
  const std::string open = "<polygon class=\"" + kind + "\"";
  for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const std::size_t end = svg.find('>', at);
    const std::size_t fill = svg.find("fill=\"#", at);
    if (end == std::string::npos || fill == std::string::npos || fill > end) continue;
    const std::string colour = svg.substr(fill + 6, 7);  // "#rrggbb"
    const bool hex = colour.size() == 7 &&
                     colour.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
    if (hex) out.push_back(colour);
  }
  return out;
}

struct Decoded {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

Decoded decode_png(const std::vector<std::uint8_t>& bytes) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  Decoded out;
  if (png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) == 0) {
    ADD_FAILURE() << image.message;
    return out;
  }
  image.format = PNG_FORMAT_RGB;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) == 0) {
    ADD_FAILURE() << image.message;
  }
  return out;
}

void expect_colour(const RgbImage& image, double column, double row, std::uint32_t expected,
                   int tolerance, const char* what) {
  const int x = static_cast<int>(std::floor(column));
  const int y = static_cast<int>(std::floor(row));
  const std::uint32_t got = image.at(x, y);
  for (int shift : {16, 8, 0}) {
    const int g = static_cast<int>((got >> shift) & 0xff);
    const int e = static_cast<int>((expected >> shift) & 0xff);
    EXPECT_LE(std::abs(g - e), tolerance)
        << what << " at pixel (" << x << ", " << y << "): got 0x" << std::hex << got
        << ", expected 0x" << expected;
  }
}

TEST(ScenePicture, SvgIsBalancedAndDrawsEveryElementOfTheFixture) {
  const nlohmann::json doc = fixture();
  const std::string svg = scene_svg(doc);
  EXPECT_EQ(unbalanced_tag(svg), "");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  // Prediction set 0: vehicles 1 and 2, 31 boxes each; truth of all three over the horizon.
  EXPECT_EQ(count(svg, "class=\"box\""), 62U);
  EXPECT_EQ(count(svg, "class=\"truth\""), 3U);
  EXPECT_EQ(count(svg, "class=\"vehicle\""), 3U);
  EXPECT_EQ(count(svg, "class=\"lane-edge\""), 2U);
  EXPECT_EQ(count(svg, "class=\"lane-marking\""), 2U);  // 3 lanes, 2 dashed markings
  EXPECT_EQ(count(svg, "stroke-dasharray"), 2U);
  EXPECT_EQ(count(svg, "class=\"y-tick\""), 3U);         // one per lane centre
  EXPECT_GE(count(svg, "class=\"x-tick\""), 5U);
  // Roles: ego green, target blue, other grey (the order of "vehicles").
  EXPECT_EQ(fills_of(svg, "vehicle"), (std::vector<std::string>{"#32cd00", "#64c8ff", "#c8c8c8"}));
  // Boxes: plasma from t0 (dark violet) to the horizon (yellow), semi-transparent.
  const std::vector<std::string> boxes = fills_of(svg, "box");
  ASSERT_EQ(boxes.size(), 62U);
  EXPECT_EQ(boxes.front(), "#f0f921");  // drawn first: the last step, at the horizon
  EXPECT_EQ(boxes.back(), "#0d0887");   // drawn last: t0
  EXPECT_EQ(count(svg, "fill-opacity=\"0.40\""), 62U);
  // Colour bar: ticks every 0.5 s over the 2 s horizon, labelled in seconds.
  EXPECT_EQ(count(svg, "class=\"colorbar-tick\""), 5U);
  for (const char* label : {">0.0<", ">0.5<", ">1.0<", ">1.5<", ">2.0<"}) {
    EXPECT_NE(svg.find(std::string("class=\"colorbar-tick-label\"")), std::string::npos);
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_NE(svg.find("time after t0 [s]"), std::string::npos);
  EXPECT_NE(svg.find("x [m]"), std::string::npos);
  EXPECT_NE(svg.find("y [m]"), std::string::npos);
  EXPECT_NE(svg.find("decision at t0 = 0.00 s (set 1 of 2)"), std::string::npos);
  EXPECT_NE(svg.find("boxes: centre position"), std::string::npos);
}

TEST(ScenePicture, DrawsTheModesOfAVehicleInsteadOfTheirHull) {
  // Vehicle 1 gets two modes (spec/highway.md `modes`): its hull split in two halves of y.
  nlohmann::json doc = fixture();
  nlohmann::json& set = doc["predictions"][0];
  nlohmann::json lower = set["boxes"]["1"], upper = set["boxes"]["1"];
  for (std::size_t k = 0; k < lower.size(); ++k) {
    const double y0 = lower[k]["y"][0].get<double>(), y1 = lower[k]["y"][1].get<double>();
    lower[k]["y"] = {y0, 0.5 * (y0 + y1)};
    upper[k]["y"] = {0.5 * (y0 + y1), y1};
  }
  set["modes"]["1"] = {{{"lanes", {1, 1}}, {"boxes", lower}}, {{"lanes", {1, 2}}, {"boxes", upper}}};
  const std::string svg = scene_svg(doc);
  EXPECT_EQ(unbalanced_tag(svg), "");
  EXPECT_EQ(count(svg, "class=\"box\""), 93U);  // 2 x 31 for vehicle 1, 31 for vehicle 2
  doc["predictions"][0]["modes"]["1"] = nlohmann::json::array();
  EXPECT_THROW((void)scene_svg(doc), InputError);  // a vehicle's modes cannot be empty
}

TEST(ScenePicture, ChoosesThePredictionSetAndSaysWhatItDraws) {
  const nlohmann::json doc = fixture();
  ScenePictureOptions options;
  options.prediction = 1;
  options.inflate_by_vehicle_size = true;
  const std::string svg = scene_svg(doc, options);
  EXPECT_NE(svg.find("decision at t0 = 1.00 s (set 2 of 2)"), std::string::npos);
  EXPECT_NE(svg.find("boxes: footprint"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"box\""), 62U);
  const SceneFrame frame = scene_frame(doc, options);
  EXPECT_DOUBLE_EQ(frame.t0, 1.0);
  // The road (12 m) would be under 150 px at true aspect: y is stretched, and the picture says so.
  EXPECT_GT(frame.y_stretch(), 1.0);
  EXPECT_NE(svg.find("y stretched x" ), std::string::npos);

  options.prediction = 2;
  EXPECT_THROW((void)scene_svg(doc, options), InputError);
}

TEST(ScenePicture, TrueAspectWhenAskedAndClippedBoxesAreReported) {
  nlohmann::json doc = fixture();
  // A diverging predictor writes unbounded bounds as null.
  doc["predictions"][0]["boxes"]["1"][30]["x"][1] = nullptr;
  doc["predictions"][0]["boxes"]["1"][30]["y"][0] = nullptr;
  ScenePictureOptions options;
  options.y_stretch = 1.0;
  const std::string svg = scene_svg(doc, options);
  EXPECT_EQ(unbalanced_tag(svg), "");
  EXPECT_EQ(count(svg, "class=\"box\""), 62U);
  EXPECT_NE(svg.find("some boxes extend beyond the picture"), std::string::npos);
  EXPECT_EQ(svg.find("stretched"), std::string::npos);
  EXPECT_DOUBLE_EQ(scene_frame(doc, options).y_stretch(), 1.0);
}

TEST(ScenePicture, RejectsADocumentThatIsNotTrajectoriesJson) {
  nlohmann::json doc = fixture();
  doc.erase("lanes");
  EXPECT_THROW((void)scene_svg(doc), InputError);
  doc = fixture();
  doc["truth"]["states"]["1"].erase(3);
  EXPECT_THROW((void)scene_png(doc), InputError);
  doc = fixture();
  doc["vehicles"][0]["role"] = "pilot";
  EXPECT_THROW((void)scene_frame(doc), InputError);
  EXPECT_THROW((void)viewer_html(nlohmann::json::object()), InputError);
  ScenePictureOptions narrow;
  narrow.width = 100;
  EXPECT_THROW((void)scene_svg(fixture(), narrow), InputError);
}

TEST(ScenePicture, PngHasTheFrameSizeAndTheColoursOfTheScene) {
  const nlohmann::json doc = fixture();
  const SceneFrame frame = scene_frame(doc);
  const std::vector<std::uint8_t> png = scene_png(doc);
  ASSERT_GE(png.size(), 8U);
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::memcmp(png.data(), signature, 8), 0);

  const RgbImage image = scene_image(doc);
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.width, frame.width);
  EXPECT_EQ(image.height, frame.height);
  const std::string svg = scene_svg(doc);
  EXPECT_NE(svg.find("width=\"1200\" height=\"" + std::to_string(frame.height) + "\""),
            std::string::npos);
  const Decoded decoded = decode_png(png);
  EXPECT_EQ(decoded.width, image.width);
  EXPECT_EQ(decoded.height, image.height);
  EXPECT_TRUE(decoded.rgb == image.pixels) << "the PNG holds other pixels than scene_image";

  // Vehicles at t0 = 0 (centres from the fixture), drawn on top of everything.
  expect_colour(image, frame.column(75.0), frame.row(4.0), 0x32cd00, 0, "ego");
  expect_colour(image, frame.column(100.0), frame.row(8.0), 0x64c8ff, 0, "target");
  expect_colour(image, frame.column(130.0), frame.row(0.0), 0xc8c8c8, 0, "other");
  // The empty road, left of the ego, and the white background outside it.
  expect_colour(image, frame.column(frame.x_min + 1.0), frame.row(4.0), 0x646464, 0, "road");
  expect_colour(image, 3.0, 3.0, 0xffffff, 0, "background");
  // Lane edge at y = -2 m, dashed marking at y = 2 m (a dash is 3 m every 9 m from x = 0).
  expect_colour(image, frame.column(frame.x_min + 1.0), frame.row(-2.0), 0xffffff, 40, "edge line");
  expect_colour(image, frame.column(91.5), frame.row(2.0), 0xffffff, 40, "dash");
  expect_colour(image, frame.column(87.0), frame.row(2.0), 0x646464, 0, "gap between dashes");
  // Inside the target's last box (t0 + 2 s) only, past the one before it: 40 % of plasma(1)
  // = #f0f921 over the road grey.
  const auto& last = doc["predictions"][0]["boxes"]["1"][30];
  const auto& before = doc["predictions"][0]["boxes"]["1"][29];
  const double x = 0.5 * (before["x"][1].get<double>() + last["x"][1].get<double>());
  const double y = 0.5 * (last["y"][0].get<double>() + last["y"][1].get<double>()) - 0.3;
  const auto mixed = [](int road, int box) { return static_cast<std::uint32_t>(std::lround(0.6 * road + 0.4 * box)); };
  const std::uint32_t expected = (mixed(100, 240) << 16) | (mixed(100, 249) << 8) | mixed(100, 33);
  expect_colour(image, frame.column(x), frame.row(y), expected, 2, "target's last box");
}

TEST(ScenePicture, ViewerIsSelfContainedAndEmbedsTheDocument) {
  nlohmann::json doc = fixture();
  const std::string html = viewer_html(doc);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("@LPVBOX_TRAJECTORIES@"), std::string::npos);
  EXPECT_NE(html.find("<canvas id=\"scene\""), std::string::npos);
  EXPECT_NE(html.find("window.onerror"), std::string::npos);
  EXPECT_NE(html.find("fixture: target changes lane"), std::string::npos);

  // A name that would close the script element early is escaped.
  doc["scenario"] = "</script><script>alert(1)</script>";
  const std::string hostile = viewer_html(doc);
  EXPECT_EQ(hostile.find("<script>alert"), std::string::npos);
  EXPECT_EQ(count(hostile, "</script>"), count(html, "</script>"));
  const std::size_t start = hostile.find("id=\"trajectories\">") + 18;
  const std::size_t end = hostile.find("</script>", start);
  EXPECT_EQ(nlohmann::json::parse(hostile.substr(start, end - start)), doc);
}

TEST(ScenePicture, WritesTheThreeFiles) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("lpvbox-scene-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_scene_pictures(dir, fixture());
  for (const char* name : {"scene.svg", "scene.png", "viewer.html"}) {
    EXPECT_GT(std::filesystem::file_size(dir / name), 1000U) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lpvbox::highway
