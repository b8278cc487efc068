#include <lpvbox/highway/prediction/lane_frames.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "bicycle_remainder.hpp"
#include "predictions_on_cache.hpp"
#include "rounded_intervals.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

namespace lpvbox::highway::detail {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kHalfPi = std::numbers::pi / 2.0;

/// sqrt(3) = tan(pi/3), enclosed (std::sqrt is correctly rounded).
const double kSqrt3Up = rounding::up(std::sqrt(3.0));
const double kSqrt3Down = rounding::down(std::sqrt(3.0));

double magnitude(const Bounds& b) { return std::max(std::abs(b[0]), std::abs(b[1])); }

/// A libm result widened by two ulps each way (glibc's sin and asin are within one).
Bounds libm_outward(double lo, double hi) {
  return {rounding::down(rounding::down(lo)), rounding::up(rounding::up(hi))};
}

/// A lower bound of sin x and an upper bound, for |x| <= 1/2 without libm: for x >= 0,
/// x - x^3/6 <= sin x <= x (and odd), rounded outward.
double sin_below(double x) {
  return x >= 0.0 ? rounding::down(x - rounding::up(x * x * x / 6.0) * (1.0 + 1e-15))
                  : rounding::down(x);
}
double sin_above(double x) { return -sin_below(-x); }

/// For 0 <= x <= 1/2: x <= asin x <= x + x^3/6 + (3/40) x^5 / (1 - x^2) (the series' terms beyond
/// the third are below 3/40 times the powers), rounded outward; odd.
double asin_above(double x) {
  if (x < 0.0) return rounding::up(x);
  const double x2 = x * x;
  return rounding::up(
      x + rounding::up((x * x2 / 6.0 + 0.075 * x * x2 * x2 / (1.0 - x2)) * (1.0 + 1e-12)));
}
double asin_below(double x) { return -asin_above(-x); }

/// sin over an interval: monotone on [-pi/2, pi/2], else [-1, 1]. Small arguments by the
/// polynomial bounds (the common case: a vehicle near its lane's heading), others by libm.
Bounds sin_of(const Bounds& psi) {
  if (!(psi[0] >= -kHalfPi && psi[1] <= kHalfPi)) return {-1.0, 1.0};
  if (psi[0] >= -0.5 && psi[1] <= 0.5) return {sin_below(psi[0]), sin_above(psi[1])};
  return libm_outward(std::sin(psi[0]), std::sin(psi[1]));
}

/// asin(clip(u, -1, 1)) over an interval (monotone), in [-pi/2, pi/2] widened.
Bounds asin_clip_of(const Bounds& u) {
  const double lo = std::clamp(u[0], -1.0, 1.0), hi = std::clamp(u[1], -1.0, 1.0);
  if (std::isnan(lo) || std::isnan(hi)) return {-2.0, 2.0};
  if (lo >= -0.5 && hi <= 0.5) return {asin_below(lo), asin_above(hi)};
  return libm_outward(std::asin(lo), std::asin(hi));
}

/// Bounds of g = asin(clip(u)) / u over 0 < |u| <= m (g(0) = 1): [1 - deficit, 1 + excess].
std::array<double, 2> asin_gain(double m) {
  if (!(m < kInfinity)) return {1.0, kInfinity};
  if (m <= 0.5) {
    // asin(u)/u - 1 = sum_{n>=1} c_n u^(2n), c_1 = 1/6, c_n <= 3/40 beyond.
    const double m2 = m * m;
    return {0.0, rounding::up((m2 / 6.0 + 0.075 * m2 * m2 / (1.0 - m2)) * (1.0 + 1e-12))};
  }
  // Increasing in |u| up to 1 (its maximum pi/2 there), (pi/2)/|u| beyond.
  const double inside = std::min(m, 1.0);
  const double excess = rounding::up((std::asin(inside) / inside - 1.0) * (1.0 + 1e-12) + 1e-15);
  const double deficit = m <= kHalfPi ? 0.0 : rounding::up(1.0 - kHalfPi / m * (1.0 - 1e-15));
  return {deficit, excess};
}

/// What a step of a mode's dynamics depends on: the lane centres it may track (two when it
/// switches inside the step; none when it switches more than once) and its speed, a priori from
/// the step's start: v(t_k) +- a_max dt, never negative (the truth does not reverse); with what
/// the enclosures of the step take from them and from Pi.
struct StepContext {
  std::array<double, 2> centres{};
  int centre_count = 0;
  Bounds speed{0.0, 0.0};
  Bounds theta4{0.0, 0.0};  ///< theta4 = (theta4 theta5) / theta5 over Pi, outward
  /// sat(c) lies between 0 and c, and |sat(c)| <= (v / l) tan(pi/3) <= `cap`.
  double cap = 0.0;
  /// The steering bound: the rate is gamma c, gamma = min(1, sqrt(3) v / (l |c|)) (up to the
  /// rounding of tan(atan), in widened()'s 1e-14); `floor` is the smallest sqrt(3) v / l.
  double floor = 0.0;
};

/// theta4 over Pi, outward (its box is that of theta4 theta5 and theta5).
Bounds theta4_of(const HighwayPredictionOptions& options) {
  const ThetaBox& th = options.theta;
  return {rounding::down(th.theta4_theta5[0] / th.theta5[1]),
          rounding::up(th.theta4_theta5[1] / th.theta5[0])};
}

/// The lateral dynamics of the truth over a box, and their remainders against the LPV forms.
struct LateralEnclosure {
  Bounds y_rate, heading_rate;
  /// The heading the controller steers to, asin(clip(u)): psi' has the sign of target - psi.
  Bounds target{kInfinity, -kInfinity};
  LateralRemainder need{kInfinity, kInfinity, kInfinity, kInfinity, kInfinity};
};

/// Over (y, psi) in `tube`, v in the step's speed, theta in Pi, the lanes the step may track.
LateralEnclosure enclose(const std::array<Bounds, 2>& tube, const StepContext& step,
                         const HighwayPredictionOptions& options) {
  const ThetaBox& th = options.theta;
  const Bounds& speed = step.speed;
  const double cap = step.cap, floor = step.floor;
  LateralEnclosure out;
  const Bounds& psi = tube[1];
  out.y_rate = add(multiply_nonnegative(speed, sin_of(psi)), Bounds{-options.omega_y, options.omega_y});
  out.heading_rate = {0.0, 0.0};
  const double psi_max = magnitude(psi);
  double gain_excess = 0.0, gain_deficit = 0.0, cut_deficit = 0.0;
  for (int c = 0; c < step.centre_count; ++c) {
    const Bounds offset =
        add(Bounds{-tube[0][1], -tube[0][0]}, step.centres[static_cast<std::size_t>(c)]);
    Bounds u{-kInfinity, kInfinity};
    if (speed[0] > 0.0) {
      const Bounds q = multiply_nonnegative(step.theta4, offset);
      // q / v over v in [v_lo, v_hi], v_lo > 0: the extremes are q_lo over one end and q_hi over
      // the other, by their signs (the smallest and largest of the four rounded quotients).
      u = {rounding::down(q[0] >= 0.0 ? q[0] / speed[1] : q[0] / speed[0]),
           rounding::up(q[1] >= 0.0 ? q[1] / speed[0] : q[1] / speed[1])};
    }
    const Bounds target = asin_clip_of(u);
    out.target = hull(out.target, target);
    const Bounds command = multiply_nonnegative(th.theta5, add(target, Bounds{-psi[1], -psi[0]}));
    out.heading_rate =
        hull(out.heading_rate, {std::max(command[0], -cap), std::min(command[1], cap)});
    const std::array<double, 2> g = asin_gain(magnitude(u));
    gain_deficit = std::max(gain_deficit, g[0]);
    gain_excess = std::max(gain_excess, g[1]);
    const double c_max = magnitude(command);
    if (c_max > floor)
      cut_deficit = std::max(cut_deficit,
                             c_max > 0.0 ? rounding::up(1.0 - floor / c_max * (1.0 - 1e-15)) : 0.0);
  }
  // sin psi >= psi - psi^3 / 6 for psi >= 0, so 1 - sinc psi <= psi^2 / 6 (and |w| <= v |psi|).
  const double psi2 = rounding::up(psi_max * psi_max);
  out.need.sinc_deficit = rounding::up(psi2 / 6.0 * (1.0 + 1e-12));
  out.need.y_rate = rounding::up(speed[1] * rounding::up(psi2 * psi_max / 6.0) * (1.0 + 1e-12));
  out.need.gain_excess = gain_excess;
  out.need.gain_deficit = gain_deficit;
  out.need.cut_deficit = cut_deficit;
  for (double* v : {&out.need.sinc_deficit, &out.need.y_rate, &out.need.gain_excess,
                    &out.need.gain_deficit, &out.need.cut_deficit}) {
    if (std::isnan(*v)) *v = kInfinity;
  }
  return out;
}

bool within(const Bounds& inner, const Bounds& outer) {
  return outer[0] <= inner[0] && inner[1] <= outer[1];
}

/// X + [0, h] F, outward.
Bounds advance(const Bounds& x, const Bounds& rate, double h) {
  return {rounding::down(x[0] + rounding::down(std::min(rate[0], 0.0) * h)),
          rounding::up(x[1] + rounding::up(std::max(rate[1], 0.0) * h))};
}

}  // namespace

HighwayPredictionOptions widened(const HighwayPredictionOptions& options,
                                 const LateralRemainder& remainder) {
  if (remainder.zero()) return options;
  HighwayPredictionOptions out = options;
  ThetaBox& th = out.theta;
  const double gamma = rounding::down(1.0 - remainder.cut_deficit);
  const double low = rounding::down(gamma * rounding::down(1.0 - remainder.gain_deficit));
  const double high = rounding::up(rounding::up(1.0 + remainder.gain_excess) * (1.0 + 1e-14));
  th.theta5 = {rounding::down(th.theta5[0] * gamma), rounding::up(th.theta5[1] * (1.0 + 1e-14))};
  th.theta4_theta5 = {rounding::down(th.theta4_theta5[0] * low),
                      rounding::up(th.theta4_theta5[1] * high)};
  return out;
}

double ladder_up(double x) {
  if (!(x > 0.0)) return 0.0;
  if (!(x <= 0x1p64)) return kInfinity;
  // exp2 and log2 are within an ulp or two: the next rung (19 % higher) is surely above x.
  const double quarter = std::ceil(4.0 * std::log2(x));
  const double value = std::exp2(quarter / 4.0);
  return value >= x ? value : std::exp2((quarter + 1.0) / 4.0);
}

namespace {

/// The speed on step k, a priori from its start: v(t_k) +- a_max dt (the longitudinal tube when
/// a_max is infinite), never negative (the truth does not reverse). Not the step's own tube,
/// whose validity needs the lag of that very step.
/// `margin`: speed_margin(options).
Bounds step_speed(const LongitudinalTrack& own, std::size_t k, double margin) {
  Bounds speed = own.v_tube[k];
  if (std::isfinite(margin))
    speed = {rounding::down(own.v[k][0] - margin), rounding::up(own.v[k][1] + margin)};
  return {std::max(speed[0], 0.0), speed[1]};
}

/// a_max dt rounded up, infinite when a_max is.
double speed_margin(const HighwayPredictionOptions& options) {
  return std::isfinite(options.max_acceleration)
             ? rounding::up(options.max_acceleration * rounding::up(options.dt))
             : kInfinity;
}

/// sqrt(3) / l rounded outward: the steering bound's rate per unit of speed.
const double kSteeringRateUp = rounding::up(kSqrt3Up / kHalfLength);
const double kSteeringRateDown = rounding::down(kSqrt3Down / kHalfLength);

/// What the steps of a sweep share.
struct SweepConstants {
  Bounds theta4;  ///< theta4_of(options)
  double margin;  ///< speed_margin(options)
};

StepContext step_context(const std::vector<int>& lanes, std::size_t k,
                         const ObservedVehicle& vehicle, const std::vector<double>& decisions,
                         double lane_width, const LongitudinalTrack& own,
                         const SweepConstants& constants) {
  // The lanes the mode follows on the step: lanes[j] from its j-th decision instant on.
  std::size_t first = 0, last = 0;
  if (vehicle.lane_changes) {
    for (const double d : decisions) {
      if (d <= static_cast<double>(k)) ++first;
      if (d < static_cast<double>(k + 1)) ++last;
    }
  }
  const std::size_t top = lanes.size() - 1;
  first = std::min(first, top);
  last = std::min(last, top);
  StepContext out;
  out.theta4 = constants.theta4;
  for (std::size_t j = first; j <= last && out.centre_count < 2; ++j) {
    const double c = lane_center(lanes[j], lane_width);
    if (out.centre_count == 0 || out.centres[0] != c)
      out.centres[static_cast<std::size_t>(out.centre_count++)] = c;
  }
  if (last > first + 1) out.centre_count = 0;  // more than one switch inside a step: not handled
  out.speed = step_speed(own, k, constants.margin);
  out.cap = rounding::up(out.speed[1] * kSteeringRateUp);
  out.floor = out.speed[0] > 0.0 ? rounding::down(out.speed[0] * kSteeringRateDown) : 0.0;
  return out;
}

/// Picard iterations after the first tube (docs/soundness.md §8).
constexpr int kPicardIterations = 3;

/// `candidate` (a tube of the step, from `tube`'s enclosure) within `tube`, its heading cut by
/// the comparison bound: within the hull of psi(t_k) and the targets over `tube`.
std::array<Bounds, 2> narrowed(const std::array<Bounds, 2>& tube,
                               const std::array<Bounds, 2>& candidate, const Bounds& heading0,
                               const Bounds& target) {
  std::array<Bounds, 2> out;
  for (std::size_t j = 0; j < 2; ++j)
    out[j] = {std::max(tube[j][0], candidate[j][0]), std::min(tube[j][1], candidate[j][1])};
  const Bounds steered = hull(heading0, target);
  const Bounds refined{std::max(out[1][0], steered[0]), std::min(out[1][1], steered[1])};
  if (refined[0] <= refined[1]) out[1] = refined;
  return out;
}

/// The Picard tube of a step from `start` (y, psi at t_k), trying from `guess` widened: the
/// tube with its heading cut by the comparison bound (hull of psi(t_k) and the targets), and the
/// enclosure of the dynamics over the tube (nullopt when none is found).
/// - `previous`, the rates (of y and psi) of the step before: the guess also holds one step of
///   them from `start` (the rates change little from step to step: the first test mostly passes).
/// - `enough`: when the needs over the tested box are within it, the enclosure over the tested
///   box is returned as it is (it holds the tube, so its needs bound the tube's, and a need
///   within the run's remainder needs nothing tighter); otherwise the enclosure is recomputed
///   over the tube itself.
std::optional<std::pair<std::array<Bounds, 2>, LateralEnclosure>> picard_tube(
    const std::array<Bounds, 2>& start, std::array<Bounds, 2> tube, const StepContext& step,
    const HighwayPredictionOptions& options, const std::array<Bounds, 2>* previous = nullptr,
    const LateralRemainder* enough = nullptr) {
  if (step.centre_count == 0) return std::nullopt;
  const double h = rounding::up(options.dt);
  // The boxes tested need no outward rounding (any box that passes the test holds the truth);
  // only the test's own arithmetic must be outward. A padding relative to the width: a heading
  // box around 0 padded by a quarter of its width each way has half as large a magnitude again,
  // and the sin remainder grows as its cube, hence a smaller one from the warm start.
  double fraction = 0.25;
  if (previous != nullptr) {
    const auto euler = [h](const Bounds& x, const Bounds& rate) {
      return Bounds{x[0] + std::min(rate[0], 0.0) * h, x[1] + std::max(rate[1], 0.0) * h};
    };
    tube = {hull(tube[0], euler(start[0], (*previous)[0])),
            hull(tube[1], euler(start[1], (*previous)[1]))};
    fraction = 0.1;
  }
  for (auto& b : tube) {
    const double pad = fraction * (b[1] - b[0]) + 1e-9 * (1.0 + magnitude(b));
    b = {b[0] - pad, b[1] + pad};
  }
  for (int attempt = 0; attempt < 8; ++attempt) {
    const LateralEnclosure f = enclose(tube, step, options);
    const std::array<Bounds, 2> next{advance(start[0], f.y_rate, h),
                                     advance(start[1], f.heading_rate, h)};
    if (within(next[0], tube[0]) && within(next[1], tube[1])) {
      // The comparison bound on the heading (f's targets, over the larger tube, bound those over
      // `next`), then the enclosure over the refined tube unless f's needs are enough.
      tube = narrowed(tube, next, start[1], f.target);
      if (!std::isfinite(tube[0][0]) || !std::isfinite(tube[0][1])) return std::nullopt;
      if (enough != nullptr && enough->covers(f.need)) return std::pair{tube, f};
      LateralEnclosure g = enclose(tube, step, options);
      // Picard iterations: the truth is in the tube T on the step, so its rates are in F(T) and
      // it is in X + [0, h] F(T) (and the comparison bound over T) too: each iteration is sound
      // without a test. A few, while the needs are not enough and the tube still shrinks (the
      // first tube of a lane change is often much wider than its fixed point).
      for (int iteration = 0; iteration < kPicardIterations; ++iteration) {
        if (enough != nullptr && enough->covers(g.need)) break;
        const std::array<Bounds, 2> again = narrowed(
            tube, {advance(start[0], g.y_rate, h), advance(start[1], g.heading_rate, h)}, start[1],
            g.target);
        if (!(again[0][0] <= again[0][1] && again[1][0] <= again[1][1])) break;
        if (!(again[1][1] - again[1][0] < 0.95 * (tube[1][1] - tube[1][0]) ||
              again[0][1] - again[0][0] < 0.95 * (tube[0][1] - tube[0][0])))
          break;
        tube = again;
        g = enclose(tube, step, options);
      }
      return std::pair{tube, g};
    }
    for (std::size_t j = 0; j < 2; ++j) {
      const Bounds grown = hull(tube[j], next[j]);
      const double pad = (attempt < 2 ? 0.5 : 1.0) * (grown[1] - grown[0]);
      tube[j] = {grown[0] - pad, grown[1] + pad};
    }
  }
  return std::nullopt;
}

/// 1 - cos psi <= min(psi^2 / 2, 2), and the truth's x' = v cos psi = v - v (1 - cos psi).
double lag_over(const Bounds& heading, const Bounds& speed) {
  const double psi_max = magnitude(heading);
  return rounding::up(speed[1] * std::min(rounding::up(psi_max * psi_max * 0.5), 2.0) *
                      (1.0 + 1e-12));
}

}  // namespace

RemainderBounds bicycle_remainders(LateralTrack& lateral, const LongitudinalTrack& own,
                                   const ObservedVehicle& vehicle, double lane_width,
                                   const std::vector<double>& decisions,
                                   const HighwayPredictionOptions& options,
                                   const LateralRemainder& run) {
  const std::size_t steps = own.x_tube.size();
  const SweepConstants constants{theta4_of(options), speed_margin(options)};
  RemainderBounds out;
  out.mode_lag_rate.assign(lateral.modes.size(), std::vector<double>(steps, 0.0));
  out.mode_need.assign(lateral.modes.size(), LateralRemainder{});
  for (std::size_t m = 0; m < lateral.modes.size(); ++m) {
    LateralMode& mode = lateral.modes[m];
    // The heading at t_k, refined along the sweep: psi' = gamma theta5 (target - psi), gamma >= 0,
    // so over a step psi stays in the hull of psi(t_k) and the step's target headings.
    Bounds heading = mode.heading[0];
    std::optional<std::array<Bounds, 2>> previous;  // the rates of the step before
    for (std::size_t k = 0; k < steps; ++k) {
      const StepContext step =
          step_context(mode.lanes, k, vehicle, decisions, lane_width, own, constants);
      const auto found = picard_tube(
          {mode.y[k], heading},
          {hull(mode.y[k], mode.y[k + 1]), hull(heading, mode.heading[k + 1])}, step, options,
          previous ? &*previous : nullptr, &run);
      previous.reset();
      if (found) previous = {found->second.y_rate, found->second.heading_rate};
      if (!found) {
        out.mode_need[m] = {kInfinity, kInfinity, kInfinity, kInfinity, kInfinity};
        out.mode_lag_rate[m][k] = rounding::up(2.0 * step.speed[1]);  // 1 - cos psi <= 2
        heading = mode.heading[k + 1];
        continue;
      }
      const auto& [tube, enclosure] = *found;
      // psi(t_k+1) lies in the step's tube too.
      const Bounds at_end{std::max(mode.heading[k + 1][0], tube[1][0]),
                          std::min(mode.heading[k + 1][1], tube[1][1])};
      if (at_end[0] <= at_end[1]) mode.heading[k + 1] = at_end;
      heading = mode.heading[k + 1];
      out.mode_need[m] = out.mode_need[m].max(enclosure.need);
      out.mode_lag_rate[m][k] = lag_over(tube[1], step.speed);
    }
  }
  hull_of_modes(lateral);  // of the refined headings
  return out;
}

std::optional<KinematicRows> nonlinear_sweep(const std::vector<int>& lanes,
                                             const LongitudinalTrack& own,
                                             const ObservedVehicle& vehicle, double lane_width,
                                             const std::vector<double>& decisions,
                                             const HighwayPredictionOptions& options) {
  const std::size_t steps = own.x_tube.size();
  const SweepConstants constants{theta4_of(options), speed_margin(options)};
  const VehicleState& err = vehicle.observation_error;
  KinematicRows out;
  out.y.resize(steps + 1);
  out.heading.resize(steps + 1);
  out.lag_rate.resize(steps);
  out.y[0] = {rounding::down(vehicle.state.y - err.y), rounding::up(vehicle.state.y + err.y)};
  out.heading[0] = {rounding::down(vehicle.state.heading - err.heading),
                    rounding::up(vehicle.state.heading + err.heading)};
  const Bounds h{rounding::down(options.dt), rounding::up(options.dt)};
  for (std::size_t k = 0; k < steps; ++k) {
    const StepContext step =
        step_context(lanes, k, vehicle, decisions, lane_width, own, constants);
    const std::array<Bounds, 2> start{out.y[k], out.heading[k]};
    if (step.centre_count == 0) return std::nullopt;
    // The first guess of the tube: the start and one Euler step from it.
    const LateralEnclosure first =
        enclose(start, step, options);
    const std::array<Bounds, 2> guess{hull(start[0], advance(start[0], first.y_rate, h[1])),
                                      hull(start[1], advance(start[1], first.heading_rate, h[1]))};
    const auto found = picard_tube(start, guess, step, options);
    if (!found) return std::nullopt;
    const auto& [tube, enclosure] = *found;
    // z(t_k+1) - z(t_k) = the integral of the rate over the step: dt times its hull on the tube.
    out.y[k + 1] = add(start[0], multiply(h, enclosure.y_rate));
    const Bounds psi = add(start[1], multiply(h, enclosure.heading_rate));
    out.heading[k + 1] = {std::max(psi[0], tube[1][0]), std::min(psi[1], tube[1][1])};
    out.y[k + 1] = {std::max(out.y[k + 1][0], tube[0][0]), std::min(out.y[k + 1][1], tube[0][1])};
    out.lag_rate[k] = lag_over(tube[1], step.speed);
  }
  return out;
}

void apply_lag(LongitudinalTrack& track, const std::vector<double>& lag_rate, double dt) {
  double lag = 0.0;  // L(t_k), rounded up
  for (std::size_t k = 0; k < track.x.size(); ++k) {
    if (lag > 0.0) track.x[k][0] = rounding::down(track.x[k][0] - lag);
    if (k < lag_rate.size()) {
      lag = rounding::up(lag + rounding::up(lag_rate[k] * rounding::up(dt)));
      track.x_tube[k][0] = rounding::down(track.x_tube[k][0] - lag);
    }
  }
}

KinematicRows kinematic_rows(const LongitudinalTrack& own, const ObservedVehicle& vehicle,
                             const HighwayPredictionOptions& options) {
  const VehicleState& err = vehicle.observation_error;
  const Bounds heading0{vehicle.state.heading - err.heading, vehicle.state.heading + err.heading};
  const double heading = std::max(magnitude(heading0), kHalfPi);
  const double worst = magnitude(heading0) <= kHalfPi ? 1.0 : 2.0;  // bounds of 1 - cos psi
  const std::size_t count = own.x.size();
  KinematicRows out;
  out.y.resize(count);
  out.heading.assign(count, Bounds{-rounding::up(heading), rounding::up(heading)});
  out.heading[0] = heading0;
  out.lag_rate.resize(count - 1);
  Bounds reach{rounding::down(vehicle.state.y - err.y), rounding::up(vehicle.state.y + err.y)};
  out.y[0] = reach;
  const double margin = speed_margin(options);
  for (std::size_t k = 0; k + 1 < count; ++k) {
    const double top = step_speed(own, k, margin)[1];
    const double grow =
        rounding::up((top + options.omega_y) * rounding::up(options.dt) * (1.0 + 1e-12));
    reach = {rounding::down(reach[0] - grow), rounding::up(reach[1] + grow)};
    out.y[k + 1] = reach;
    out.lag_rate[k] = rounding::up(worst * top * (1.0 + 1e-12));
  }
  return out;
}

}  // namespace lpvbox::highway::detail
