#include "scene_layout.hpp"

#include "../../io/axis_ticks.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/road.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace lpvbox::highway::scene {

std::string hex(Rgb colour) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", colour.r, colour.g, colour.b);
  return text;
}

Rgb plasma(double s) {
  // matplotlib's plasma at 0, 0.1, ..., 1.
  static constexpr std::array<std::array<int, 3>, 11> samples{{{13, 8, 135},
                                                               {65, 4, 157},
                                                               {106, 0, 168},
                                                               {143, 13, 164},
                                                               {177, 42, 144},
                                                               {204, 71, 120},
                                                               {225, 100, 98},
                                                               {242, 132, 75},
                                                               {252, 166, 54},
                                                               {252, 206, 37},
                                                               {240, 249, 33}}};
  const double position = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * 10.0;
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(position), 9);
  const double f = position - static_cast<double>(i);
  const auto mix = [&](std::size_t c) {
    const double value = (1.0 - f) * samples[i][c] + f * samples[i + 1][c];
    return static_cast<std::uint8_t>(std::lround(value));
  };
  return {mix(0), mix(1), mix(2)};
}

namespace {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfLength = 2.5;  // spec/highway.md "Vehicles": 5 m x 2 m
constexpr double kHalfWidth = 1.0;
constexpr double kShoulder = 2.0;    // grey beyond the edge lines [m]
constexpr double kBoxAlpha = 0.4;
constexpr double kMinBoxPixels = 1.5;  // thinner boxes would vanish (zero width at t0)
constexpr double kMinRoadPixels = 150.0;

const Rgb kRoad{100, 100, 100};  // the paper's road grey
const Rgb kWhite{255, 255, 255};
const Rgb kBlack{0, 0, 0};
const Rgb kInk{40, 40, 40};

[[noreturn]] void bad(const std::string& where, const std::string& expected, const json& got) {
  std::string text = got.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  throw InputError("trajectories: " + where + ": expected " + expected + ", got " + text);
}

const json& field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) bad(where, "an object", object);
  const auto it = object.find(key);
  if (it == object.end()) bad(where, std::string("a field \"") + key + "\"", object);
  return *it;
}

double number(const json& value, const std::string& where) {
  if (!value.is_number()) bad(where, "a number", value);
  return value.get<double>();
}

/// An interval bound; null is how trajectories.json writes a bound that is not finite.
double bound(const json& value, double if_null, const std::string& where) {
  return value.is_null() ? if_null : number(value, where);
}

std::array<double, 2> interval(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 2) bad(where, "an interval [lo, hi]", value);
  return {bound(value[0], -kInf, where + "/0"), bound(value[1], kInf, where + "/1")};
}

std::string id_text(const json& id, const std::string& where) {
  if (id.is_string()) return id.get<std::string>();
  if (id.is_number_integer()) return std::to_string(id.get<long long>());
  bad(where, "an integer or a string", id);
}

enum class Role { ego, target, other };

struct VehicleDrawing {
  std::string id;
  Role role = Role::other;
  std::vector<std::array<double, 4>> states;  // truth, one row per entry of truth.t
};

struct BoxRow {
  std::array<double, 2> x;
  std::array<double, 2> y;
};

struct Document {
  std::string scenario;
  std::string predictor;
  int lanes = 3;
  double dt = 0.0;
  double horizon = 0.0;
  std::vector<double> t;
  std::vector<VehicleDrawing> vehicles;  // the order of "vehicles", then the rest of "states"
  std::size_t prediction_count = 0;
  double t0 = 0.0;
  // Per vehicle, its series of boxes (one per step): its modes where the file has them
  // (spec/highway.md: their union holds the vehicle), else its one series of hull boxes.
  std::map<std::string, std::vector<std::vector<BoxRow>>> boxes;
};

/// One series of boxes (x and y of each step) at `at`.
std::vector<BoxRow> read_box_rows(const json& rows, const std::string& at) {
  if (!rows.is_array()) bad(at, "an array of boxes", rows);
  std::vector<BoxRow> list;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string row = at + "/" + std::to_string(k);
    list.push_back({interval(field(rows[k], "x", row), row + "/x"),
                    interval(field(rows[k], "y", row), row + "/y")});
  }
  return list;
}

Document read_document(const json& doc, std::size_t prediction) {
  Document out;
  if (!doc.is_object()) bad("/", "an object", doc);
  if (const auto it = doc.find("scenario"); it != doc.end() && it->is_string()) {
    out.scenario = it->get<std::string>();
  }
  if (const auto it = doc.find("predictor"); it != doc.end() && it->is_string()) {
    out.predictor = it->get<std::string>();
  }
  const json& lanes = field(doc, "lanes", "/");
  if (!lanes.is_number_integer() || lanes.get<long long>() < 1 || lanes.get<long long>() > 64) {
    bad("/lanes", "an integer in [1, 64]", lanes);
  }
  out.lanes = lanes.get<int>();
  out.dt = number(field(doc, "dt", "/"), "/dt");
  out.horizon = number(field(doc, "horizon", "/"), "/horizon");
  if (!(out.dt > 0.0)) bad("/dt", "a positive number", doc["dt"]);
  if (!(out.horizon > 0.0)) bad("/horizon", "a positive number", doc["horizon"]);

  std::map<std::string, Role> roles;
  std::vector<std::string> order;
  const json& vehicles = field(doc, "vehicles", "/");
  if (!vehicles.is_array()) bad("/vehicles", "an array", vehicles);
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const std::string where = "/vehicles/" + std::to_string(i);
    const std::string id = id_text(field(vehicles[i], "id", where), where + "/id");
    const json& role = field(vehicles[i], "role", where);
    if (role == "ego") {
      roles[id] = Role::ego;
    } else if (role == "target") {
      roles[id] = Role::target;
    } else if (role == "other") {
      roles[id] = Role::other;
    } else {
      bad(where + "/role", "\"ego\", \"target\" or \"other\"", role);
    }
    order.push_back(id);
  }

  const json& truth = field(doc, "truth", "/");
  const json& t = field(truth, "t", "/truth");
  if (!t.is_array() || t.empty()) bad("/truth/t", "a non-empty array of times", t);
  for (std::size_t k = 0; k < t.size(); ++k) out.t.push_back(number(t[k], "/truth/t/" + std::to_string(k)));
  const json& states = field(truth, "states", "/truth");
  if (!states.is_object()) bad("/truth/states", "an object {id: [[x, y, v, psi], ...]}", states);
  for (const auto& [id, rows] : states.items()) {
    if (std::find(order.begin(), order.end(), id) == order.end()) order.push_back(id);
  }
  for (const std::string& id : order) {
    const auto it = states.find(id);
    if (it == states.end()) continue;  // listed but never simulated: nothing to draw
    const std::string where = "/truth/states/" + id;
    if (!it->is_array() || it->size() != out.t.size()) {
      bad(where, "an array of " + std::to_string(out.t.size()) + " states (one per time)", *it);
    }
    VehicleDrawing vehicle;
    vehicle.id = id;
    vehicle.role = roles.count(id) != 0 ? roles[id] : Role::other;
    for (std::size_t k = 0; k < it->size(); ++k) {
      const json& row = (*it)[k];
      const std::string at = where + "/" + std::to_string(k);
      if (!row.is_array() || row.size() != 4) bad(at, "a state [x, y, v, psi]", row);
      vehicle.states.push_back({number(row[0], at), number(row[1], at), number(row[2], at),
                                number(row[3], at)});
    }
    out.vehicles.push_back(std::move(vehicle));
  }

  const json& predictions = field(doc, "predictions", "/");
  if (!predictions.is_array()) bad("/predictions", "an array", predictions);
  out.prediction_count = predictions.size();
  if (predictions.empty()) {
    // Nothing predicted yet: draw the road at the first time.
    if (prediction != 0) bad("/predictions", "at least " + std::to_string(prediction + 1) + " sets", predictions);
    out.t0 = out.t.front();
    return out;
  }
  if (prediction >= predictions.size()) {
    throw InputError("trajectories: prediction " + std::to_string(prediction) +
                     ": expected an index below the " + std::to_string(predictions.size()) +
                     " prediction sets of the document");
  }
  const std::string where = "/predictions/" + std::to_string(prediction);
  const json& set = predictions[prediction];
  out.t0 = number(field(set, "t0", where), where + "/t0");
  const json& boxes = field(set, "boxes", where);
  if (!boxes.is_object()) bad(where + "/boxes", "an object {id: [box, ...]}", boxes);
  for (const auto& [id, rows] : boxes.items())
    out.boxes[id] = {read_box_rows(rows, where + "/boxes/" + id)};
  if (const auto modes = set.find("modes"); modes != set.end()) {
    if (!modes->is_object()) bad(where + "/modes", "an object {id: [mode, ...]}", *modes);
    for (const auto& [id, list] : modes->items()) {
      const std::string at = where + "/modes/" + id;
      if (!list.is_array() || list.empty()) bad(at, "a non-empty array of modes", list);
      std::vector<std::vector<BoxRow>>& series = out.boxes[id];
      series.clear();
      for (std::size_t m = 0; m < list.size(); ++m) {
        const std::string mode = at + "/" + std::to_string(m);
        series.push_back(read_box_rows(field(list[m], "boxes", mode), mode + "/boxes"));
      }
    }
  }
  return out;
}

/// The truth index nearest to `time`.
std::size_t nearest_index(const std::vector<double>& t, double time) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (std::abs(t[k] - time) < std::abs(t[best] - time)) best = k;
  }
  return best;
}

/// Truth indices from the decision time to the end of the horizon.
std::pair<std::size_t, std::size_t> horizon_indices(const Document& doc) {
  const std::size_t first = nearest_index(doc.t, doc.t0);
  std::size_t last = first;
  const double end = doc.t0 + doc.horizon + 1e-6 * doc.dt;
  while (last + 1 < doc.t.size() && doc.t[last + 1] <= end) ++last;
  return {first, last};
}

double nice_stretch(double needed) {
  if (needed <= 1.0) return 1.0;
  for (const double s : {1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0}) {
    if (s >= needed) return s;
  }
  return 10.0 * std::ceil(needed / 10.0);
}

std::string format(double value, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string out = text;
  if (out == "-0" || out.rfind("-0.", 0) == 0) {
    // "-0.0" for a value that rounds to zero.
    bool zero = true;
    for (const char c : out) zero = zero && (c == '-' || c == '0' || c == '.');
    if (zero) out.erase(0, 1);
  }
  return out;
}

Rgb body_colour(Role role) {
  switch (role) {
    case Role::ego: return {50, 205, 0};     // the paper's green
    case Role::target: return {100, 200, 255};  // the paper's light blue
    case Role::other: return {200, 200, 200};
  }
  return {200, 200, 200};
}

Rgb trajectory_colour(Role role) {
  switch (role) {
    case Role::ego: return {10, 90, 0};
    case Role::target: return {30, 50, 200};
    case Role::other: return {30, 30, 30};
  }
  return {30, 30, 30};
}

std::string role_label(const VehicleDrawing& vehicle) {
  switch (vehicle.role) {
    case Role::ego: return "ego";
    case Role::target: return "target";
    case Role::other: return vehicle.id;
  }
  return vehicle.id;
}

class Builder {
 public:
  explicit Builder(Picture& picture) : picture_(picture) {}

  void fill(std::vector<Point> points, Rgb colour, double alpha, const std::string& kind, bool clip,
            bool stroke = false, Rgb stroke_colour = {}) {
    Item item;
    item.type = Item::Type::fill;
    item.fill = {std::move(points), colour, alpha, stroke, stroke_colour, clip, kind};
    picture_.items.push_back(std::move(item));
  }

  void rect(double x0, double y0, double x1, double y1, Rgb colour, double alpha,
            const std::string& kind, bool clip = false) {
    fill({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, colour, alpha, kind, clip);
  }

  void line(std::vector<Point> points, Rgb colour, double width, const std::string& kind,
            bool clip = false, double dash_on = 0.0, double dash_off = 0.0, double offset = 0.0) {
    Item item;
    item.type = Item::Type::line;
    item.line = {std::move(points), colour, width, dash_on, dash_off, offset, clip, kind};
    picture_.items.push_back(std::move(item));
  }

  void text(double x, double y, std::string content, double size, Anchor anchor,
            const std::string& kind, Rgb colour = kInk) {
    Item item;
    item.type = Item::Type::text;
    item.text = {{x, y}, std::move(content), size, anchor, colour, kind};
    picture_.items.push_back(std::move(item));
  }

 private:
  Picture& picture_;
};

}  // namespace

Picture build_picture(const json& trajectories, const ScenePictureOptions& options) {
  if (options.width < 400 || options.width > 20000) {
    throw InputError("scene picture: width: expected 400 to 20000 px, got " +
                     std::to_string(options.width));
  }
  const Document doc = read_document(trajectories, options.prediction);
  const auto [first, last] = horizon_indices(doc);

  // x range: the vehicles at t0 and their true future, with margins.
  double x_lo = kInf;
  double x_hi = -kInf;
  for (const VehicleDrawing& vehicle : doc.vehicles) {
    for (std::size_t k = first; k <= last; ++k) {
      if (!std::isfinite(vehicle.states[k][0])) continue;
      x_lo = std::min(x_lo, vehicle.states[k][0] - kHalfLength);
      x_hi = std::max(x_hi, vehicle.states[k][0] + kHalfLength);
    }
  }
  if (!(x_lo <= x_hi)) {
    x_lo = 0.0;
    x_hi = 60.0;
  }
  x_lo -= 10.0;
  x_hi += 10.0;
  if (x_hi - x_lo < 60.0) {
    const double middle = 0.5 * (x_lo + x_hi);
    x_lo = middle - 30.0;
    x_hi = middle + 30.0;
  }
  if (options.x_range) {
    x_lo = options.x_range->first;
    x_hi = options.x_range->second;
    if (!(std::isfinite(x_lo) && std::isfinite(x_hi) && x_lo < x_hi)) {
      throw InputError("scene picture: x_range: expected finite lo < hi, got [" + format(x_lo, 3) +
                       ", " + format(x_hi, 3) + "]");
    }
  }

  Picture picture;
  SceneFrame& frame = picture.frame;
  frame.width = options.width;
  frame.left = 56.0;
  frame.top = 40.0;
  const double right = static_cast<double>(options.width) - 20.0;
  frame.x_min = x_lo;
  frame.x_max = x_hi;
  frame.scale_x = (right - frame.left) / (x_hi - x_lo);
  const double road_top = -0.5 * kLaneWidth;
  const double road_bottom = road_top + kLaneWidth * doc.lanes;
  frame.y_top = road_top - kShoulder;
  frame.y_bottom = road_bottom + kShoulder;
  double stretch = nice_stretch(kMinRoadPixels / (kLaneWidth * doc.lanes * frame.scale_x));
  if (options.y_stretch) {
    stretch = *options.y_stretch;
    if (!(std::isfinite(stretch) && stretch > 0.0 && stretch <= 1000.0)) {
      throw InputError("scene picture: y_stretch: expected a number in (0, 1000], got " +
                       format(stretch, 3));
    }
  }
  frame.scale_y = frame.scale_x * stretch;
  frame.t0 = doc.t0;
  const double bottom = frame.row(frame.y_bottom);
  const double bar_top = bottom + 44.0;
  frame.height = static_cast<int>(std::ceil(bar_top + 12.0 + 50.0));
  picture.background = kWhite;
  picture.clip_rect = {frame.left, frame.top, right, bottom};

  Builder draw(picture);
  // The road: grey, white edge lines, dashed lane markings (3 m every 9 m, fixed to the road).
  draw.fill({{frame.left, frame.top}, {right, frame.top}, {right, bottom}, {frame.left, bottom}},
            kRoad, 1.0, "road", false, true, kBlack);
  for (const double y : {road_top, road_bottom}) {
    draw.line({{frame.left, frame.row(y)}, {right, frame.row(y)}}, kWhite, 2.0, "lane-edge", true);
  }
  constexpr double kDash = 3.0;
  constexpr double kPeriod = 9.0;
  const double phase = x_lo - kPeriod * std::floor(x_lo / kPeriod);
  for (int lane = 1; lane < doc.lanes; ++lane) {
    const double y = frame.row(road_top + kLaneWidth * lane);
    draw.line({{frame.left, y}, {right, y}}, kWhite, 2.0, "lane-marking", true,
              kDash * frame.scale_x, (kPeriod - kDash) * frame.scale_x, phase * frame.scale_x);
  }

  // Boxes, latest first so that the early, small ones stay visible on top.
  bool clipped = false;
  std::size_t steps = 0;
  for (const auto& [id, series] : doc.boxes) {
    for (const std::vector<BoxRow>& rows : series) steps = std::max(steps, rows.size());
  }
  const double horizon_steps = std::max(1.0, std::round(doc.horizon / doc.dt));
  const double grow_x = options.inflate_by_vehicle_size ? kHalfLength : 0.0;
  const double grow_y = options.inflate_by_vehicle_size ? kHalfWidth : 0.0;
  const double view_x0 = x_lo - 1.0;
  const double view_x1 = x_hi + 1.0;
  const double view_y0 = frame.y_top - 1.0;
  const double view_y1 = frame.y_bottom + 1.0;
  for (std::size_t step = steps; step-- > 0;) {
    const Rgb colour = plasma(static_cast<double>(step) / horizon_steps);
    for (const VehicleDrawing& vehicle : doc.vehicles) {
      const auto it = doc.boxes.find(vehicle.id);
      if (it == doc.boxes.end()) continue;
      for (const std::vector<BoxRow>& rows : it->second) {
        if (step >= rows.size()) continue;
        const BoxRow& box = rows[step];
        double bx0 = box.x[0] - grow_x;
        double bx1 = box.x[1] + grow_x;
        double by0 = box.y[0] - grow_y;
        double by1 = box.y[1] + grow_y;
        if (std::isnan(bx0) || std::isnan(bx1) || std::isnan(by0) || std::isnan(by1)) continue;
        if (bx1 < view_x0 || bx0 > view_x1 || by1 < view_y0 || by0 > view_y1) {
          clipped = true;
          continue;
        }
        if (bx0 < view_x0 || bx1 > view_x1 || by0 < view_y0 || by1 > view_y1) clipped = true;
        bx0 = std::max(bx0, view_x0);
        bx1 = std::min(bx1, view_x1);
        by0 = std::max(by0, view_y0);
        by1 = std::min(by1, view_y1);
        double px0 = frame.column(bx0);
        double px1 = frame.column(bx1);
        double py0 = frame.row(by0);
        double py1 = frame.row(by1);
        const auto widen = [](double& a, double& b) {
          if (b - a < kMinBoxPixels) {
            const double middle = 0.5 * (a + b);
            a = middle - 0.5 * kMinBoxPixels;
            b = middle + 0.5 * kMinBoxPixels;
          }
        };
        widen(px0, px1);
        widen(py0, py1);
        draw.rect(px0, py0, px1, py1, colour, kBoxAlpha, "box", true);
      }
    }
  }

  // True trajectories over the horizon.
  for (const VehicleDrawing& vehicle : doc.vehicles) {
    std::vector<Point> points;
    for (std::size_t k = first; k <= last; ++k) {
      const auto& z = vehicle.states[k];
      if (std::isfinite(z[0]) && std::isfinite(z[1])) points.push_back({frame.column(z[0]), frame.row(z[1])});
    }
    if (points.size() >= 2) draw.line(std::move(points), trajectory_colour(vehicle.role), 2.0, "truth", true);
  }

  // The vehicles at t0: 5 m x 2 m, rotated by the heading (in metres, then mapped).
  for (const VehicleDrawing& vehicle : doc.vehicles) {
    const auto& z = vehicle.states[first];
    if (!(std::isfinite(z[0]) && std::isfinite(z[1]) && std::isfinite(z[3]))) continue;
    const double c = std::cos(z[3]);
    const double s = std::sin(z[3]);
    std::vector<Point> corners;
    for (const auto& [u, w] : {std::pair{kHalfLength, kHalfWidth}, std::pair{-kHalfLength, kHalfWidth},
                               std::pair{-kHalfLength, -kHalfWidth}, std::pair{kHalfLength, -kHalfWidth}}) {
      corners.push_back({frame.column(z[0] + c * u - s * w), frame.row(z[1] + s * u + c * w)});
    }
    draw.fill(std::move(corners), body_colour(vehicle.role), 1.0, "vehicle", true, true, kBlack);
    const double label_y = std::min(frame.row(z[1] - kHalfWidth), frame.row(z[1] + kHalfWidth)) - 5.0;
    if (z[0] >= x_lo && z[0] <= x_hi && label_y > frame.top + 10.0) {
      draw.text(frame.column(z[0]), label_y, role_label(vehicle), 11.0, Anchor::middle, "label", kWhite);
    }
  }

  // Axes: x ticks below the road, y ticks at the lane centres.
  const double x_step = lpvbox::detail::nice_step_at_least(80.0 / frame.scale_x);
  const int x_decimals = x_step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(x_step)));
  for (const double x : lpvbox::detail::ticks_at_multiples(x_lo, x_hi, x_step)) {
    const double px = frame.column(x);
    draw.line({{px, bottom}, {px, bottom + 5.0}}, kInk, 1.0, "x-tick");
    draw.text(px, bottom + 18.0, format(x, x_decimals), 12.0, Anchor::middle, "x-tick-label");
  }
  draw.text(right, bottom + 34.0, "x [m]", 12.0, Anchor::end, "axis-label");
  for (int lane = 0; lane < doc.lanes; ++lane) {
    const double y = Road::lane_center(lane);
    const double py = frame.row(y);
    draw.line({{frame.left - 5.0, py}, {frame.left, py}}, kInk, 1.0, "y-tick");
    draw.text(frame.left - 8.0, py + 4.0, format(y, 0), 12.0, Anchor::end, "y-tick-label");
  }
  draw.text(4.0, frame.top - 6.0, "y [m]", 12.0, Anchor::start, "axis-label");

  // Title and notes.
  std::string title = doc.scenario.empty() ? std::string("highway") : doc.scenario;
  if (!doc.predictor.empty()) title += ", " + doc.predictor + " predictor";
  title += ", decision at t0 = " + format(doc.t0, 2) + " s";
  if (doc.prediction_count > 1) {
    title += " (set " + std::to_string(options.prediction + 1) + " of " +
             std::to_string(doc.prediction_count) + ")";
  }
  draw.text(frame.left, 18.0, title, 14.0, Anchor::start, "title");
  std::string notes = options.inflate_by_vehicle_size ? "boxes: footprint [x]+-2.5 m x [y]+-1 m"
                                                      : "boxes: centre position [x] x [y]";
  if (stretch != 1.0) notes += "; y stretched x" + format(stretch, stretch == std::floor(stretch) ? 0 : 1);
  // Bottom right, under the legend (the title may fill the top line).
  draw.text(right, bar_top + 29.0, notes, 12.0, Anchor::end, "notes");
  if (clipped) draw.text(right, bar_top + 45.0, "some boxes extend beyond the picture", 12.0, Anchor::end, "notes");

  // Colour bar: time after the decision, 0 to the horizon.
  const double bar_left = frame.left;
  const double bar_width = std::min(360.0, 0.4 * (right - frame.left));
  constexpr int kSlices = 64;
  for (int i = 0; i < kSlices; ++i) {
    const double a = bar_left + bar_width * i / kSlices;
    const double b = bar_left + bar_width * (i + 1) / kSlices;
    draw.rect(a, bar_top, b + 0.5, bar_top + 12.0, plasma((i + 0.5) / kSlices), 1.0, "colorbar");
  }
  const double t_step = lpvbox::detail::nice_step_at_least(doc.horizon / 5.0);
  const int t_decimals = t_step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(t_step) - 1e-9));
  for (const double t : lpvbox::detail::ticks_at_multiples(0.0, doc.horizon, t_step)) {
    const double px = bar_left + bar_width * t / doc.horizon;
    draw.line({{px, bar_top + 12.0}, {px, bar_top + 16.0}}, kInk, 1.0, "colorbar-tick");
    draw.text(px, bar_top + 29.0, format(t, t_decimals), 12.0, Anchor::middle, "colorbar-tick-label");
  }
  draw.text(bar_left + bar_width * 0.5, bar_top - 5.0, "time after t0 [s]", 12.0, Anchor::middle,
            "axis-label");

  // Legend, right of the colour bar.
  double lx = bar_left + bar_width + 40.0;
  const double ly = bar_top;
  for (const Role role : {Role::ego, Role::target, Role::other}) {
    draw.fill({{lx, ly}, {lx + 20.0, ly}, {lx + 20.0, ly + 9.0}, {lx, ly + 9.0}}, body_colour(role), 1.0,
              "legend", false, true, kBlack);
    const char* name = role == Role::ego ? "ego" : role == Role::target ? "target" : "other";
    draw.text(lx + 26.0, ly + 10.0, name, 12.0, Anchor::start, "legend-label");
    // 12 px per character: the PNG's bitmap font, wider than the SVG's.
    lx += 26.0 + 12.0 * static_cast<double>(std::string(name).size()) + 20.0;
  }
  draw.line({{lx, ly + 5.0}, {lx + 24.0, ly + 5.0}}, trajectory_colour(Role::target), 2.0, "legend");
  draw.text(lx + 30.0, ly + 10.0, "true trajectory", 12.0, Anchor::start, "legend-label");
  return picture;
}

}  // namespace lpvbox::highway::scene

namespace lpvbox::highway {

SceneFrame scene_frame(const nlohmann::json& trajectories, const ScenePictureOptions& options) {
  return scene::build_picture(trajectories, options).frame;
}

std::uint32_t RgbImage::at(int x, int y) const {
  LPVBOX_DEMAND(x >= 0 && x < width && y >= 0 && y < height);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  return (std::uint32_t{pixels[i]} << 16) | (std::uint32_t{pixels[i + 1]} << 8) | pixels[i + 2];
}

}  // namespace lpvbox::highway
