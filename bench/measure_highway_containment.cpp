/// @file
/// Issue 5, part 6: how often the per-vehicle interval predictor
/// (highway/prediction/vehicle_predictor.hpp) contains the *nonlinear* bicycle truth
/// (highway/episode/simulation.hpp), and why it misses where it does. Not a Google Benchmark
/// program and not run in CI: it prints tables (docs/highway.md, "Containment of the nonlinear
/// bicycle truth").
///
/// For each scenario (A-D, scenarios.hpp) and predictor (novel, naive), over seeds s = first ..
/// first + seeds - 1 (the seed draws the drivers' true theta in Pi and, for D, the traffic):
/// simulate the true traffic with the scenario's prediction callback, compare every predicted box
/// with the truth, and sort every box by the conditions of the LPV form that the truth breaks in
/// the window [t0, t] of that box (see `Condition`): a box that misses must break one, and the
/// ones it breaks name the assumption behind the miss.
///
///   measure_highway_containment [--seeds N] [--first-seed S] [--scenario A|B|C|D|D40|all]
///                               [--predictor novel|naive|both] [--lane-changes on|off|both]
///                               [--omega-x X] [--omega-y Y] [--list-misses N]
///                               [--combinations on|off] [--remainders on|off]
///
/// `--lane-changes on` keeps the scenario's own setting (A-C have no lane changes, D's traffic has
/// them). Experiments that check the explanation: `--lane-changes off` runs the same vehicles
/// (same theta, lanes, speeds, drawn from the same seed) with MOBIL lane changes off; `--omega-x`,
/// `--omega-y` override the predictor's disturbance bounds (default 1 and 0.5 m/s; the truth has
/// no disturbance, so with 0 the bounds cover nothing but the LPV truth, and every miss is the
/// nonlinearity's).
/// Progress goes to stderr only when stderr is a terminal.

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace {

using namespace lpvbox::highway;
using lpvbox::Method;

constexpr double kTolerance = 1e-9;  // check_containment's default
constexpr std::array<std::string_view, 4> kComponents{"x", "y", "v", "heading"};

/// The conditions under which the bicycle truth of a vehicle is, at one instant, a trajectory of
/// the LPV form the predictor contains (docs/highway.md, "Containment of the nonlinear bicycle
/// truth"). Each rewrites a nonlinearity as an admissible parameter or disturbance:
/// - the lateral controller's asin: theta5 (asin(clip(u)) - psi) with u = theta4 (y_L - y) / v
///   is the LPV heading rate theta5 (theta4' (y_L - y) / v - psi) with the effective gain
///   theta4' = theta4 asin(clip(u)) / u, admissible while theta4' theta5 lies in Pi's
///   [6.83, 9.83] (asin(u) / u >= 1 grows with |u|: a lane change pushes it out);
/// - y' = v sin(psi) is v psi + (v sin(psi) - v psi): inside |omega_y| while
///   v |psi - sin psi| <= omega_y;
/// - x' = v cos(psi) is v - v (1 - cos psi): inside |omega_x| while v (1 - cos psi) <= omega_x;
/// - the steering bound |beta| <= pi/3 does not cut the heading rate (else psi' is the LPV
///   rate scaled down, theta5 out of [4.93, 5.07] for all but the smallest cuts: every cut
///   counts);
/// - the acceleration bound |a| <= 6: the clipped command is theta1' (v0 - v) + eta2' m2 +
///   eta3' m3 for some theta1' in [0.15, 0.45] and eta in [0, theta-bar] (the predictor's
///   eta(t) of the min terms m2, m3 <= 0), which holds while v0 - v <= 6 / 0.15 = 40 m/s;
/// - the order along x: the truth's front vehicle was ahead at t0 (an assumption of
///   predict_traffic, vehicle_predictor.hpp).
/// A window [t0, t] satisfying all of them at every step is inside the guarantee; the
/// conditions are checked at the simulation steps only.
enum Condition : unsigned {
  kOrderChanged = 1U << 0,           ///< a front vehicle of the window was behind at t0
  kGainOutsidePi = 1U << 1,          ///< theta4' theta5 outside [6.83, 9.83] (asin, lane change)
  kHeadingRateSaturated = 1U << 2,   ///< |beta| <= pi/3 cuts the heading rate
  kLateralRateResidual = 1U << 3,    ///< v |psi - sin psi| > omega_y
  kPositionRateResidual = 1U << 4,   ///< v (1 - cos psi) > omega_x
  kAccelerationSaturated = 1U << 5,  ///< the clipped acceleration is no admissible LPV value
};
constexpr int kConditionCount = 6;
constexpr std::array<std::string_view, kConditionCount> kConditionNames{
    "order along x changed (a front vehicle was behind at t0)",
    "asin linearised: theta4' theta5 = theta4 theta5 asin(u)/u outside [6.83, 9.83]",
    "steering bound |beta| <= pi/3 cuts the heading rate",
    "sin linearised: v |psi - sin psi| > omega_y",
    "cos linearised: v (1 - cos psi) > omega_x",
    "acceleration bound |a| <= 6 not an admissible LPV value"};

/// What the truth of vehicle i did over the window [s0, s] of a box, kept as running values
/// while s advances.
struct Window {
  unsigned broken = 0;          ///< Conditions that fail at some step of the window
  double max_off_centre = 0.0;  ///< max |y - y_L| [m]
  double max_heading = 0.0;     ///< max |psi| [rad]
  bool lane_changed = false;    ///< the target lane changed in (t0, t]
  double min_speed = std::numeric_limits<double>::infinity();
  double max_gain = 0.0;  ///< max theta4' theta5 (Pi: <= 9.83)
  /// integral over the window of max(v (1 - cos psi) - omega_x, 0): the most the truth's x can
  /// fall behind a box that holds its speed (trapezoids on the steps) [m].
  double position_lag = 0.0;
  double previous_lag_rate = 0.0;
};

/// The LPV form's bounds the conditions use.
struct FormBounds {
  double omega_x = 1.0, omega_y = 0.5;
  ThetaBox theta;
};

class WindowTracker {
 public:
  WindowTracker(const Episode& e, const FormBounds& bounds, std::size_t i, std::size_t s0)
      : e_(e), bounds_(bounds), i_(i), s0_(s0) {}

  /// Adds step r (r = s0, s0 + 1, ...).
  void add(std::size_t r) {
    const VehicleState& z = e_.states[r][i_];
    const int lane = e_.target_lanes[r][i_];
    const double lane_y = Road::lane_center(lane);
    const DriverParameters& theta = *e_.vehicles[i_].theta;
    Window& w = window_;
    w.max_off_centre = std::max(w.max_off_centre, std::abs(z.y - lane_y));
    w.max_heading = std::max(w.max_heading, std::abs(z.heading));
    w.min_speed = std::min(w.min_speed, z.v);
    if (lane != e_.target_lanes[s0_][i_]) w.lane_changed = true;

    // The front vehicle the simulation uses on [t_r, t_{r+1}) (none after the last step).
    const VehicleState* front_state = nullptr;
    if (r + 1 < e_.states.size()) {
      const auto front = front_vehicle(e_.states[r], e_.target_lanes[r], i_, lane);
      if (front) {
        front_state = &e_.states[r][*front];
        if (!(e_.states[s0_][*front].x > e_.states[s0_][i_].x)) w.broken |= kOrderChanged;
      }
    }

    // The lateral controller's effective gain theta4' theta5.
    const double product = theta[3] * theta[4];
    double gain = product;
    const double lateral_speed = theta[3] * (lane_y - z.y);
    if (z.v > 0.0 && lateral_speed != 0.0) {
      const double u = lateral_speed / z.v;
      gain = product * std::asin(std::clamp(u, -1.0, 1.0)) / u;
    }
    w.max_gain = std::max(w.max_gain, gain);
    constexpr double slack = 1e-12;  // theta4 = p / theta5 is drawn: the product's rounding
    if (gain > bounds_.theta.theta4_theta5[1] * (1.0 + slack) ||
        gain < bounds_.theta.theta4_theta5[0] * (1.0 - slack))
      w.broken |= kGainOutsidePi;

    const double heading_rate = lateral_heading_rate(theta[3], theta[4], z, lane_y);
    if (std::abs(steering_for_heading_rate(heading_rate, z.v)) > kMaxSteering)
      w.broken |= kHeadingRateSaturated;
    if (z.v * std::abs(z.heading - std::sin(z.heading)) > bounds_.omega_y)
      w.broken |= kLateralRateResidual;
    const double lag_rate = z.v * (1.0 - std::cos(z.heading));
    if (lag_rate > bounds_.omega_x) w.broken |= kPositionRateResidual;
    const double beyond = std::max(lag_rate - bounds_.omega_x, 0.0);
    if (r > s0_) w.position_lag += 0.5 * (w.previous_lag_rate + beyond) * e_.dt;
    w.previous_lag_rate = beyond;

    if (!acceleration_admissible(theta, z, front_state)) w.broken |= kAccelerationSaturated;
  }

  [[nodiscard]] const Window& window() const { return window_; }

 private:
  /// Whether the applied (clipped) acceleration is theta1' (v0 - v) + eta2' m2 + eta3' m3 for
  /// some admissible theta1', eta2', eta3' (an interval of values, since the set is a box).
  bool acceleration_admissible(const DriverParameters& theta, const VehicleState& z,
                               const VehicleState* front) const {
    const double v0 = e_.vehicles[i_].desired_speed;
    const double command = linear_acceleration(theta, v0, z, front);
    const double applied = saturate(Control{command, 0.0}, z.v).acceleration;
    if (applied == command) return true;
    const ThetaBox& box = bounds_.theta;
    double low = std::min(box.theta1[0] * (v0 - z.v), box.theta1[1] * (v0 - z.v));
    double high = std::max(box.theta1[0] * (v0 - z.v), box.theta1[1] * (v0 - z.v));
    if (front != nullptr) {
      // The min terms are <= 0, and eta in [0, theta-bar] scales them down to 0.
      low += box.theta2[1] * std::min(front->v - z.v, 0.0);
      low += box.theta3[1] * std::min(front->x - z.x - (kJamDistance + z.v * kTimeGap), 0.0);
    }
    return low <= applied && applied <= high;
  }

  const Episode& e_;
  const FormBounds& bounds_;
  std::size_t i_, s0_;
  Window window_;
};

/// One missed box.
struct Miss {
  std::uint64_t seed = 0;
  int id = 0;
  double t0 = 0.0, t = 0.0;
  std::array<double, 4> excess{};  ///< per component, 0 when inside
  Window window;
  bool below_x = false;  ///< the truth's x is below the box (behind it)

  [[nodiscard]] double largest() const { return *std::max_element(excess.begin(), excess.end()); }
  [[nodiscard]] std::size_t largest_component() const {
    return static_cast<std::size_t>(std::max_element(excess.begin(), excess.end()) -
                                    excess.begin());
  }
};

/// Counts over the boxes of one set of broken conditions.
struct ConditionTally {
  long long boxes = 0;
  long long outside = 0;
  std::array<long long, 4> outside_per_component{};
  std::array<double, 4> max_excess{};
  double min_off_centre = std::numeric_limits<double>::infinity();  ///< min of max |y - y_L|
  double max_off_centre = 0.0;
  double min_speed = std::numeric_limits<double>::infinity();
  long long lane_changes = 0;  ///< boxes whose window is a lane change (|y - y_L| > 0.5 m)
};

/// Counts of one (scenario, predictor, variant) over all seeds.
struct Tally {
  long long checked = 0;
  long long outside = 0;
  long long lane_changes = 0;  ///< target-lane changes of the other vehicles, all episodes
  std::array<long long, 4> per_component{};
  std::map<unsigned, ConditionTally> by_conditions;  ///< key: the broken conditions
  std::optional<Miss> worst;
  std::vector<Miss> misses;
  /// Over the x misses below the box with the order along x kept: the largest excess /
  /// position_lag (<= 1: the cos lag beyond omega_x accounts for the miss).
  double max_x_excess_over_lag = 0.0;
  long long x_misses_below = 0;
};

/// Every box of every (prediction, vehicle, step) against the truth, by the conditions its
/// window breaks; the totals are cross-checked against check_containment.
void tally_episode(const Episode& e, const FormBounds& bounds, std::uint64_t seed, Tally& tally) {
  std::unordered_map<int, std::size_t> index_of;
  for (std::size_t i = 0; i < e.vehicles.size(); ++i) index_of[e.vehicles[i].id] = i;
  const std::size_t last = e.states.size() - 1;
  for (std::size_t s = 1; s <= last; ++s)
    for (std::size_t i = 1; i < e.vehicles.size(); ++i)
      if (e.target_lanes[s][i] != e.target_lanes[s - 1][i]) ++tally.lane_changes;

  long long checked = 0, outside = 0;
  for (std::size_t p = 0; p < e.predictions.size(); ++p) {
    const TrafficPrediction& prediction = e.predictions[p];
    const auto s0 = static_cast<std::size_t>(e.decision_indices[p]);
    for (std::size_t v = 0; v < prediction.ids.size(); ++v) {
      const std::size_t i = index_of.at(prediction.ids[v]);
      WindowTracker tracker(e, bounds, i, s0);
      for (std::size_t k = 0; k < prediction.boxes[v].size() && s0 + k <= last; ++k) {
        const std::size_t s = s0 + k;
        tracker.add(s);
        const Window& window = tracker.window();
        const VehicleState& z = e.states[s][i];
        const StateBox& box = prediction.boxes[v][k];
        const std::array<double, 4> value{z.x, z.y, z.v, z.heading};
        const std::array<const std::array<double, 2>*, 4> box_bounds{&box.x, &box.y, &box.v,
                                                                     &box.heading};
        ConditionTally& group = tally.by_conditions[window.broken];
        ++group.boxes;
        group.min_off_centre = std::min(group.min_off_centre, window.max_off_centre);
        group.max_off_centre = std::max(group.max_off_centre, window.max_off_centre);
        group.min_speed = std::min(group.min_speed, window.min_speed);
        if (window.max_off_centre > 0.5) ++group.lane_changes;
        Miss miss;
        bool out = false;
        for (std::size_t c = 0; c < 4; ++c) {
          const auto& b = *box_bounds[c];
          double excess = std::max(b[0] - value[c], value[c] - b[1]);
          if (std::isnan(b[0]) || std::isnan(b[1]))
            excess = std::numeric_limits<double>::infinity();
          if (excess > kTolerance) {
            miss.excess[c] = excess;
            out = true;
          }
        }
        ++checked;
        if (!out) continue;
        ++outside;
        miss.seed = seed;
        miss.id = prediction.ids[v];
        miss.t0 = prediction.t0;
        miss.t = e.t[s];
        miss.window = window;
        miss.below_x = z.x < box.x[0];
        ++group.outside;
        for (std::size_t c = 0; c < 4; ++c) {
          if (miss.excess[c] > 0.0) {
            ++tally.per_component[c];
            ++group.outside_per_component[c];
          }
          group.max_excess[c] = std::max(group.max_excess[c], miss.excess[c]);
        }
        if (miss.excess[0] > 0.0 && miss.below_x && (window.broken & kOrderChanged) == 0) {
          ++tally.x_misses_below;
          tally.max_x_excess_over_lag =
              std::max(tally.max_x_excess_over_lag, window.position_lag > 0.0
                                                        ? miss.excess[0] / window.position_lag
                                                        : std::numeric_limits<double>::infinity());
        }
        if (!tally.worst || miss.largest() > tally.worst->largest()) tally.worst = miss;
        tally.misses.push_back(miss);
      }
    }
  }
  tally.checked += checked;
  tally.outside += outside;
  // The same counts as the library's check.
  const ContainmentReport report = check_containment(e, kTolerance);
  LPVBOX_DEMAND(report.checked == checked && report.outside == outside);
}

std::string conditions_text(unsigned broken) {
  if (broken == 0) return "none (inside the LPV form)";
  std::string text;
  for (int c = 0; c < kConditionCount; ++c) {
    if ((broken & (1U << c)) == 0) continue;
    if (!text.empty()) text += "; ";
    text += kConditionNames[static_cast<std::size_t>(c)];
  }
  return text;
}

struct Arguments {
  int seeds = 100;
  std::uint64_t first_seed = 0;
  std::vector<std::string> scenarios{"A", "B", "C", "D", "D40"};
  std::vector<Method> predictors{Method::novel, Method::naive};
  std::vector<bool> lane_changes{true};
  std::optional<double> omega_x, omega_y;  ///< overrides of the predictor's disturbance bounds
  bool remainders = false;  ///< HighwayPredictionOptions::bicycle_remainders (issue 20)
  int list_misses = 5;
  bool combinations = false;  ///< also print the table by combination of conditions
};

[[noreturn]] void usage(const std::string& message) {
  std::fprintf(stderr,
               "measure_highway_containment: %s\nusage: measure_highway_containment [--seeds N] "
               "[--first-seed S] [--scenario A|B|C|D|D40|all] [--predictor novel|naive|both] "
               "[--lane-changes on|off|both] [--omega-x X] [--omega-y Y] [--list-misses N] "
               "[--combinations on|off] [--remainders on|off]\n",
               message.c_str());
  std::exit(2);
}

double number(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
    usage(key + ": expected a number, got " + text);
  return value;
}

Arguments parse(int argc, char** argv) {
  Arguments args;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    if (a + 1 >= argc) usage("missing value after " + key);
    const std::string value = argv[++a];
    if (key == "--seeds") {
      const double n = number(key, value);
      if (n < 1 || n != std::floor(n)) usage("--seeds: expected an integer >= 1, got " + value);
      args.seeds = static_cast<int>(n);
    } else if (key == "--first-seed") {
      const double n = number(key, value);
      if (n < 0 || n != std::floor(n))
        usage("--first-seed: expected an integer >= 0, got " + value);
      args.first_seed = static_cast<std::uint64_t>(n);
    } else if (key == "--scenario") {
      if (value == "all") continue;
      if (value != "D40" && !builtin_scenario(value))
        usage("--scenario: expected A, B, C, D, D40 or all, got " + value);
      args.scenarios = {value};
    } else if (key == "--predictor") {
      if (value == "both") continue;
      const auto kind = method_from_string(value);
      if (!kind || *kind == Method::subdivision)
        usage("--predictor: expected novel, naive or both, got " + value);
      args.predictors = {*kind};
    } else if (key == "--lane-changes") {
      if (value == "on") {
        args.lane_changes = {true};
      } else if (value == "off") {
        args.lane_changes = {false};
      } else if (value == "both") {
        args.lane_changes = {true, false};
      } else {
        usage("--lane-changes: expected on, off or both, got " + value);
      }
    } else if (key == "--omega-x") {
      args.omega_x = number(key, value);
    } else if (key == "--omega-y") {
      args.omega_y = number(key, value);
    } else if (key == "--remainders") {
      if (value != "on" && value != "off") usage("--remainders: expected on or off, got " + value);
      args.remainders = value == "on";
    } else if (key == "--combinations") {
      if (value != "on" && value != "off")
        usage("--combinations: expected on or off, got " + value);
      args.combinations = value == "on";
    } else if (key == "--list-misses") {
      args.list_misses = static_cast<int>(number(key, value));
    } else {
      usage("unknown argument " + key);
    }
  }
  return args;
}

/// The scenario with every vehicle listed explicitly (theta, lane, speeds as build_traffic draws
/// them from the seed) and lane changes off: the same traffic without MOBIL.
Scenario without_lane_changes(const Scenario& scenario) {
  Scenario fixed = scenario;
  fixed.vehicles.clear();
  fixed.traffic.reset();
  for (const TrafficVehicle& vehicle : build_traffic(scenario)) {
    if (vehicle.role == VehicleRole::ego) continue;
    VehicleSpec spec;
    spec.lane = vehicle.lane;
    spec.x = vehicle.initial.x;
    spec.v = vehicle.initial.v;
    spec.v0 = vehicle.desired_speed;
    spec.theta = vehicle.theta;
    spec.lane_changes = false;
    fixed.vehicles.push_back(spec);
  }
  return fixed;
}

HighwayPredictionOptions options_for(const Scenario& scenario, const Arguments& args) {
  HighwayPredictionOptions options = prediction_options(scenario);
  if (args.omega_x) options.omega_x = *args.omega_x;
  if (args.omega_y) options.omega_y = *args.omega_y;
  options.bicycle_remainders = args.remainders;
  validate(options);
  return options;
}

/// The scenario's prediction callback, with the disturbance bounds overridden if asked.
PredictionCallback callback_for(const Scenario& scenario, const Arguments& args) {
  if (!args.omega_x && !args.omega_y && !args.remainders) return make_prediction_callback(scenario);
  const HighwayPredictionOptions options = options_for(scenario, args);
  return [options](const TrafficSnapshot& snapshot) { return predict_traffic(snapshot, options); };
}

std::string label_of(const std::string& scenario, Method predictor, bool lane_changes) {
  return scenario + " " + std::string(to_string(predictor)) +
         (lane_changes ? "" : " (lane changes off)");
}

void print_row(const std::string& scenario, Method predictor, bool lane_changes, int seeds,
               const Tally& tally) {
  const double rate =
      tally.checked ? 1.0 - static_cast<double>(tally.outside) / static_cast<double>(tally.checked)
                    : 1.0;
  std::printf("| %s | %s | %s | %d | %lld | %lld | %lld | %.5f %% |", scenario.c_str(),
              std::string(to_string(predictor)).c_str(), lane_changes ? "as set" : "off", seeds,
              tally.lane_changes, tally.checked, tally.outside, 100.0 * rate);
  if (tally.worst) {
    const Miss& w = *tally.worst;
    std::printf(" %.3g %s (vehicle %d, seed %llu, t0 = %g s, t = %.3f s) |", w.largest(),
                std::string(kComponents[w.largest_component()]).c_str(), w.id,
                static_cast<unsigned long long>(w.seed), w.t0, w.t);
  } else {
    std::printf(" none |");
  }
  for (const long long count : tally.per_component) std::printf(" %lld |", count);
  std::printf("\n");
}

/// One row per condition: the boxes whose window breaks it (alone or with others), and their
/// misses; then the boxes inside the LPV form (no condition broken), where a miss would
/// contradict the guarantee.
void print_conditions(const std::string& label, const Tally& tally, bool combinations) {
  std::printf(
      "\n%s: boxes by the conditions their window [t0, t] breaks (a box may break "
      "several)\n",
      label.c_str());
  std::printf(
      "| condition broken | boxes | share | of which lane changes (max |y - y_L| > 0.5 m) "
      "| min speed | outside | outside x, y, v, heading | largest excess x, y, v, "
      "heading |\n");
  std::printf("|:---|---:|---:|---:|---:|---:|:---|:---|\n");
  for (int c = -1; c < kConditionCount; ++c) {
    ConditionTally sum;
    for (const auto& [broken, g] : tally.by_conditions) {
      if (c < 0 ? broken != 0 : (broken & (1U << c)) == 0) continue;
      sum.boxes += g.boxes;
      sum.outside += g.outside;
      sum.lane_changes += g.lane_changes;
      sum.min_speed = std::min(sum.min_speed, g.min_speed);
      for (std::size_t k = 0; k < 4; ++k) {
        sum.outside_per_component[k] += g.outside_per_component[k];
        sum.max_excess[k] = std::max(sum.max_excess[k], g.max_excess[k]);
      }
    }
    if (c >= 0 && sum.boxes == 0) continue;
    const std::string name = c < 0 ? std::string("none (inside the LPV form: guaranteed)")
                                   : std::string(kConditionNames[static_cast<std::size_t>(c)]);
    std::printf(
        "| %s | %lld | %.3f %% | %lld | %.3g m/s | %lld | %lld, %lld, %lld, %lld | %.3g m, "
        "%.3g m, %.3g m/s, %.3g rad |\n",
        name.c_str(), sum.boxes,
        tally.checked ? 100.0 * static_cast<double>(sum.boxes) / static_cast<double>(tally.checked)
                      : 0.0,
        sum.lane_changes, sum.min_speed, sum.outside, sum.outside_per_component[0],
        sum.outside_per_component[1], sum.outside_per_component[2], sum.outside_per_component[3],
        sum.max_excess[0], sum.max_excess[1], sum.max_excess[2], sum.max_excess[3]);
  }
  if (combinations) {
    std::printf("\nby combination of broken conditions:\n");
    std::printf(
        "| broken conditions | boxes | lane changes | max |y - y_L| in [min, max] | min "
        "speed | outside | outside x, y, v, heading | largest excess x, y, v, heading |\n");
    std::printf("|:---|---:|---:|:---|---:|---:|:---|:---|\n");
    for (const auto& [broken, g] : tally.by_conditions) {
      std::printf(
          "| %s | %lld | %lld | [%.3g, %.3g] m | %.3g m/s | %lld | %lld, %lld, %lld, "
          "%lld | %.3g m, %.3g m, %.3g m/s, %.3g rad |\n",
          conditions_text(broken).c_str(), g.boxes, g.lane_changes, g.min_off_centre,
          g.max_off_centre, g.min_speed, g.outside, g.outside_per_component[0],
          g.outside_per_component[1], g.outside_per_component[2], g.outside_per_component[3],
          g.max_excess[0], g.max_excess[1], g.max_excess[2], g.max_excess[3]);
    }
  }
  if (tally.x_misses_below > 0) {
    std::printf(
        "x misses behind the box, order along x kept: %lld; largest excess / integral of "
        "max(v (1 - cos psi) - omega_x, 0) over the window: %.3g (<= 1: the cos lag accounts "
        "for them)\n",
        tally.x_misses_below, tally.max_x_excess_over_lag);
  }
}

void list_misses(const Tally& tally, int count) {
  if (count <= 0 || tally.misses.empty()) return;
  std::vector<Miss> sorted = tally.misses;
  std::sort(sorted.begin(), sorted.end(),
            [](const Miss& a, const Miss& b) { return a.largest() > b.largest(); });
  std::printf("largest misses (excess x, y, v, heading | the window [t0, t]):\n");
  for (int n = 0; n < count && n < static_cast<int>(sorted.size()); ++n) {
    const Miss& m = sorted[static_cast<std::size_t>(n)];
    const Window& w = m.window;
    std::printf(
        "  seed %llu vehicle %d t0 %g t %.3f: %.3g %.3g %.3g %.3g | max |y - y_L| %.3g, "
        "max |psi| %.3g, lane changed %s, min v %.3g, max theta4' theta5 %.4g, cos lag "
        "%.3g m | %s\n",
        static_cast<unsigned long long>(m.seed), m.id, m.t0, m.t, m.excess[0], m.excess[1],
        m.excess[2], m.excess[3], w.max_off_centre, w.max_heading, w.lane_changed ? "yes" : "no",
        w.min_speed, w.max_gain, w.position_lag, conditions_text(w.broken).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parse(argc, argv);
    const bool show_progress = isatty(STDERR_FILENO) == 1;
    if (args.remainders) std::printf("bicycle remainders on (issue 20)\n\n");
    if (args.omega_x || args.omega_y) {
      std::printf("predictor disturbance bounds overridden: omega_x %s, omega_y %s\n\n",
                  args.omega_x ? std::to_string(*args.omega_x).c_str() : "default",
                  args.omega_y ? std::to_string(*args.omega_y).c_str() : "default");
    }
    std::vector<std::pair<std::string, Tally>> results;
    std::printf(
        "| scenario | predictor | MOBIL | seeds | lane changes made | boxes checked "
        "| boxes outside | containment rate | largest miss | outside in x | y | v | "
        "heading |\n");
    std::printf("|:---|:---|:---|---:|---:|---:|---:|---:|:---|---:|---:|---:|---:|\n");
    for (const std::string& name : args.scenarios) {
      for (const Method predictor : args.predictors) {
        for (const bool lane_changes : args.lane_changes) {
          Tally tally;
          for (int n = 0; n < args.seeds; ++n) {
            const std::uint64_t seed = args.first_seed + static_cast<std::uint64_t>(n);
            // D40: D with 40 m gaps, every driver braking at the clip from the start.
            Scenario scenario = *builtin_scenario(name == "D40" ? "D" : name);
            if (name == "D40") scenario.traffic->spacing = 40.0, scenario.name = "D40";
            scenario.seed = seed;
            scenario.predictor = predictor;
            if (!lane_changes) scenario = without_lane_changes(scenario);
            const Episode episode = simulate(scenario, callback_for(scenario, args));
            const HighwayPredictionOptions options = options_for(scenario, args);
            tally_episode(episode, FormBounds{options.omega_x, options.omega_y, options.theta},
                          seed, tally);
            if (show_progress) {
              std::fprintf(stderr, "\r%s: seed %d/%d   ",
                           label_of(name, predictor, lane_changes).c_str(), n + 1, args.seeds);
            }
          }
          if (show_progress) std::fprintf(stderr, "\n");
          print_row(name, predictor, lane_changes, args.seeds, tally);
          results.emplace_back(label_of(name, predictor, lane_changes), std::move(tally));
        }
      }
    }
    for (const auto& [label, tally] : results) {
      print_conditions(label, tally, args.combinations);
      list_misses(tally, args.list_misses);
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "measure_highway_containment: %s\n", error.what());
    return 1;
  }
}
