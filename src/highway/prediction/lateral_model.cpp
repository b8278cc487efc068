#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/lane_frames.hpp>
#include <lpvbox/highway/prediction/lateral_lyapunov.hpp>
#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "../../model/affine_vertices.hpp"
#include "bicycle_remainder.hpp"
#include "highway_cache.hpp"
#include "model_run.hpp"
#include "predictions_on_cache.hpp"
#include "rounded_intervals.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace lpvbox::highway {

using detail::add;
using detail::hull;

namespace {

/// One parameter of a lateral form: p in [lower, upper] multiplies `matrix`.
struct LateralTerm {
  const char* name;
  double lower, upper;
  Eigen::Matrix2d matrix;
};

/// A lateral form: e' = (A + sum_j p_j M_j) e + [omega_y, 0], B = I.
struct LateralForm {
  Eigen::Matrix2d A;
  std::array<LateralTerm, 3> terms;
  int count;
  const char* name;
  const char* second_state;
};

/// The bound of |rho| = |v'/v| over a piece with this speed interval: 0 when the speed is one
/// value (then v' = 0), otherwise a_max / v_lo.
double rate_bound(const Bounds& speed, const HighwayPredictionOptions& options) {
  return speed[0] == speed[1] ? 0.0 : rounding::up(options.max_acceleration / speed[0]);
}

/// The interval of c = theta5 - rho in the rate form.
Bounds damping_interval(const Bounds& speed, const HighwayPredictionOptions& options) {
  const double rho = rate_bound(speed, options);
  return {rounding::down(options.theta.theta5[0] - rho), rounding::up(options.theta.theta5[1] + rho)};
}

/// The spec's form (lateral_system) or the rate form (lateral_rate_system) over `speed`; the
/// rate form's second state divided by `scale`, a power of two (u = w / scale: e1' = scale u,
/// u' = -(theta4 theta5 / scale) e1 - c u, exact divisions).
LateralForm lateral_form(const Bounds& speed, const HighwayPredictionOptions& options,
                         bool rate_form, double scale = 1.0, double sinc_low = 1.0) {
  LPVBOX_DEMAND(speed[0] > 0.0 && speed[0] <= speed[1]);
  const ThetaBox& th = options.theta;
  Eigen::Matrix2d lower_left, lower_right;
  lower_left << 0.0, 0.0, -1.0, 0.0;
  lower_right << 0.0, 0.0, 0.0, -1.0;
  LateralForm form;
  if (rate_form) {
    const Bounds c = damping_interval(speed, options);
    form.A << 0.0, scale, 0.0, 0.0;
    form.terms[0] = {"theta4*theta5", th.theta4_theta5[0] / scale, th.theta4_theta5[1] / scale,
                     lower_left};
    form.terms[1] = {"theta5-rho", c[0], c[1], lower_right};
    form.count = 2;
    form.name = "lateral-rate";
    form.second_state = "v (psi - psi_L)";
    return form;
  }
  Eigen::Matrix2d upper_right;
  upper_right << 0.0, 1.0, 0.0, 0.0;
  // q = theta4 theta5 / v over the box, rounded outward.
  const double q_lo = rounding::down(th.theta4_theta5[0] / speed[1]);
  const double q_hi = rounding::up(th.theta4_theta5[1] / speed[0]);
  form.A = Eigen::Matrix2d::Zero();
  // y' = v sin(psi) = (v sinc psi) psi: the spec's form with v's lower bound times the lower
  // bound of sinc over the heading box (issue 20; 1 for the LPV form).
  form.terms[0] = {"v", sinc_low == 1.0 ? speed[0] : rounding::down(speed[0] * sinc_low), speed[1],
                   upper_right};
  form.terms[1] = {"theta4*theta5/v", q_lo, q_hi, lower_left};
  form.terms[2] = {"theta5", th.theta5[0], th.theta5[1], lower_right};
  form.count = 3;
  form.name = "lateral";
  form.second_state = "psi - psi_L";
  return form;
}

/// The LpvSystem of a form, from e0, with the input box [-r, r] x {0} (r: `half_width`).
LpvSystem lateral_lpv(const LateralForm& form, const Box& e0, double half_width) {
  std::vector<AffineTerm> terms;
  for (int j = 0; j < form.count; ++j) {
    const LateralTerm& t = form.terms[static_cast<std::size_t>(j)];
    terms.push_back({t.name, t.lower, t.upper, t.matrix});
  }
  LpvSystem system(
      UncertainDynamics::affine(form.A, terms), Eigen::Matrix2d::Identity(),
      InputBounds::constant(
          Eigen::Vector2d(-half_width, 0.0), Eigen::Vector2d(half_width, 0.0)),
      e0);
  system.name = form.name;
  system.state_names = {"y - y_L", form.second_state};
  return system;
}

/// The polytope of UncertainDynamics::affine(form.A, terms) (its centre, the mean, and its
/// vertices minus the centre) in fixed size: the same values. Written into `out`.
const lpvbox::detail::FixedSizePolytope& lateral_polytope(const LateralForm& form,
                                                          lpvbox::detail::FixedSizePolytope& out) {
  const auto count = static_cast<std::size_t>(form.count);
  const auto lower = [&](std::size_t j) { return form.terms[j].lower; };
  const auto upper = [&](std::size_t j) { return form.terms[j].upper; };
  const auto matrix = [&](std::size_t j) -> const Eigen::Matrix2d& { return form.terms[j].matrix; };
  out.centre = lpvbox::detail::affine_mean(form.A, count, lower, upper, matrix);
  lpvbox::detail::affine_vertices(form.A, out.centre, count, lower, upper, matrix, out.vertices);
  return out;
}

}  // namespace

LpvSystem lateral_system(const Bounds& speed, const Box& e0, const HighwayPredictionOptions& options) {
  return lateral_lpv(lateral_form(speed, options, false), e0, options.omega_y);
}

LpvSystem lateral_rate_system(const Bounds& speed, const Box& e0, const HighwayPredictionOptions& options) {
  LPVBOX_DEMAND(std::isfinite(options.max_acceleration));
  return lateral_lpv(lateral_form(speed, options, true), e0, options.omega_y);
}

namespace {

/// The end of the NumericalError of coordinates too ill-conditioned for guaranteed bounds.
constexpr const char* lateral_hint = " (highway lateral model)";

/// One lane hypothesis during a run: its current lane, the box of e in that lane's frame at the
/// current time, its novel run and Lyapunov level, and its rows so far.
struct ModeRun {
  int lane = 0;
  Box e;
  std::optional<lpvbox::detail::FixedBasisRunner> runner;
  double level = INFINITY;  // bound of W at the start of the current piece (restarts: infinity)
  // The trajectories whose speed stayed >= lateral_min_speed (the fast branch, `e`) may still
  // exist; the others (the slow branch) have road-frame y in `slow`, since step `since`.
  bool fast = true;
  bool slow_started = false;
  Bounds slow{INFINITY, -INFINITY};
  double since = 0.0;
  LateralMode out;
};

/// predict_lateral() in one of the two forms (the spec's, or the rate form), modes only (the
/// caller forms the hull).
LateralTrack predict_lateral_in(const ObservedVehicle& vehicle, const LongitudinalTrack& own,
                                int lanes, double lane_width, const std::vector<double>& decisions,
                                const HighwayPredictionOptions& given, detail::HighwayCache* cache,
                                bool rate_form, std::vector<double>& decays,
                                const detail::LateralRemainder& remainder) {
  // The bicycle's remainders as a wider box of theta (asin, steering bound): the same runs.
  const HighwayPredictionOptions options = detail::widened(given, remainder);
  const Eigen::Index steps = static_cast<Eigen::Index>(own.x_tube.size());
  const auto count = static_cast<std::size_t>(steps + 1);
  // Per lane hypothesis (mode): the box of e = [y - y_L, psi - psi_L] of the trajectories that
  // follow its lanes, L its current lane.
  std::vector<ModeRun> modes;
  const VehicleState& err = vehicle.observation_error;
  // In the rate form the second state is u = w / scale, w = v (psi - psi_L) (lateral_rate_system),
  // scale the power of two nearest the middle of the horizon's speeds: the basis of A0 then
  // weighs e1 and u as the spec's form weighs e1 and psi at that speed (tighter than w itself:
  // for an exact speed the two forms coincide).
  Bounds all_speeds{INFINITY, -INFINITY};
  for (const Bounds& v : own.v_tube) all_speeds = hull(all_speeds, v);
  all_speeds = {std::max(all_speeds[0], options.lateral_min_speed),
                std::max(all_speeds[1], options.lateral_min_speed)};
  const double scale =
      rate_form ? std::exp2(std::round(std::log2(0.5 * (all_speeds[0] + all_speeds[1])))) : 1.0;
  const Bounds heading0{vehicle.state.heading - err.heading, vehicle.state.heading + err.heading};
  Bounds second0 = rate_form ? detail::multiply(own.v.front(), heading0) : heading0;
  second0 = {second0[0] / scale, second0[1] / scale};  // exact
  for (const int lane : followed_lane_set(vehicle.target_lane, options.lane_model, lanes)) {
    const double yl = lane_center(lane, lane_width);
    const Bounds ey = add(Bounds{vehicle.state.y - err.y, vehicle.state.y + err.y}, -yl);
    ModeRun& m = modes.emplace_back();
    m.lane = lane;
    m.e = Box(Eigen::Vector2d(ey[0], second0[0]), Eigen::Vector2d(ey[1], second0[1]));
    m.out.lanes = {lane};
    m.out.y.assign(count, Bounds{INFINITY, -INFINITY});
    m.out.heading.assign(count, Bounds{INFINITY, -INFINITY});
  }
  detail::LateralScratch& scratch = cache->lateral_scratch;
  // Sub-horizon breakpoints (in steps): every lateral_refresh_steps, and the decision instants.
  std::vector<double>& breaks = scratch.breaks;
  breaks.clear();
  for (Eigen::Index k = 0; k <= steps; k += options.lateral_refresh_steps) breaks.push_back(static_cast<double>(k));
  breaks.push_back(static_cast<double>(steps));
  const bool switches = vehicle.lane_changes;
  if (switches) {
    for (const double d : decisions) {  // a fractional instant gets its own pieces of its step
      breaks.insert(breaks.end(), {std::floor(d), d, std::ceil(d)});
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  const auto is_decision = [&](double at) {
    return switches && std::find(decisions.begin(), decisions.end(), at) != decisions.end();
  };

  // The heading of the model's second state at grid step k: w / v in the rate form. The model
  // runs only while the speed tube is >= lateral_min_speed (else the kinematic bound takes
  // over), so v(t_k) >= lateral_min_speed > 0 there.
  const auto heading_of = [&](std::size_t k, const Bounds& scaled) {
    if (!rate_form) return scaled;
    const Bounds second{scaled[0] * scale, scaled[1] * scale};  // w, exact
    const Bounds v{std::max(own.v[k][0], options.lateral_min_speed),
                   std::max(own.v[k][1], options.lateral_min_speed)};
    const double lo = std::min(second[0] / v[0], second[0] / v[1]);
    const double hi = std::max(second[1] / v[0], second[1] / v[1]);
    return Bounds{rounding::down(lo), rounding::up(hi)};
  };
  const auto record = [&](std::size_t k, ModeRun& m, const Bounds& ey, const Bounds& heading) {
    m.out.y[k] = add(ey, lane_center(m.lane, lane_width));
    m.out.heading[k] = heading;  // straight road: psi_L = 0
  };
  // Novel method: one fixed basis per mode for the whole horizon (no wrapping at refreshes), with
  // the centre A0 at the middle of the parameter box over the whole horizon.
  std::shared_ptr<const MetzlerTransform> transform;  // of A0, shared by every mode's runner
  Eigen::Matrix2d A0;
  {
    const Bounds& all = all_speeds;
    const double v_mid = 0.5 * (all[0] + all[1]);
    const double q_mid = 0.5 * (options.theta.theta4_theta5[0] / all[1] + options.theta.theta4_theta5[1] / all[0]);
    const double t5_mid = 0.5 * (options.theta.theta5[0] + options.theta.theta5[1]);
    A0 << 0.0, v_mid, -q_mid, -t5_mid;
    if (rate_form) {
      A0 << 0.0, scale,
          -0.5 * (options.theta.theta4_theta5[0] + options.theta.theta4_theta5[1]) / scale, -t5_mid;
    }
  }
  // The input box: omega_y, plus in the rate form the sin remainder |w (1 - sinc psi)| on e1'
  // (the truth's y' = v sin psi = w sinc psi); the spec's form takes the sin remainder in v's
  // bound instead (sinc_low), and the heading's remainders are in the widened theta box
  // (docs/highway.md, "The remainders of the nonlinear bicycle").
  const double y_input =
      remainder.y_rate == 0.0 ? options.omega_y : rounding::up(options.omega_y + remainder.y_rate);
  const double half_width = rate_form ? y_input : options.omega_y;
  const double sinc_low = rate_form || remainder.sinc_deficit == 0.0
                              ? 1.0
                              : rounding::down(1.0 - remainder.sinc_deficit);
  const auto system_of = [&](const Bounds& speed, const Box& e) {
    return lateral_lpv(lateral_form(speed, options, rate_form, scale, sinc_low), e, half_width);
  };
  const InputBounds& input = cache->lateral_input(half_width);
  // The Lyapunov bound of the rate form (lateral_lyapunov.hpp; not for the naive baseline), in
  // either form (the spec's second state psi is w / v): per mode, its level bounds
  // W = sqrt(e^T P e), e = [y - y_L, w], at the start of the current piece. P is chosen for the
  // largest |rho| of the horizon (rounded up to a multiple of 0.5, at most 4, beyond which no
  // common P decays); each piece certifies its own rate for its own rho.
  const LateralLyapunov* form = nullptr;
  if (options.method != Method::naive && std::isfinite(options.max_acceleration)) {
    double v_lo = INFINITY;
    for (const Bounds& v : own.v_tube) v_lo = std::min(v_lo, v[0]);
    double v_hi = -INFINITY;
    for (const Bounds& v : own.v_tube) v_hi = std::max(v_hi, v[1]);
    // rate_bound() of the whole horizon: 0 when the speed is one value throughout.
    const double rho = v_lo == v_hi ? 0.0 : options.max_acceleration / std::max(v_lo, options.lateral_min_speed);
    // (P is chosen for the given box; its decay is certified for the widened one.)
    form = &lateral_lyapunov(given.theta, std::min(4.0, std::ceil(2.0 * rho) / 2.0));
  }
  // The bound is for e = [y - y_L, w] with e1' = w + d1: for the bicycle d1 also carries the sin
  // remainder w (sinc psi - 1), in either form (infinite when the fixed point turned the rate
  // form off: then no cut).
  const double gain = form != nullptr ? rounding::up(form->input_gain * y_input) : 0.0;
  const auto reanchor = [&]() {
    // Every mode splits: it keeps its lane (its run goes on), or switches to a neighbouring lane,
    // where e in the new frame is e + (y_old - y_new, 0) and a new run starts from that box
    // (its level too). The children follow their parent, so the order is the same in both forms.
    std::vector<ModeRun> next;
    next.reserve(3 * modes.size());
    for (ModeRun& m : modes) {
      const ModeRun& kept = next.emplace_back(std::move(m));
      for (const int lane : {kept.lane - 1, kept.lane + 1}) {
        if (lane < 0 || lane >= lanes) continue;
        ModeRun moved;
        moved.lane = lane;
        moved.out.lanes = kept.out.lanes;
        moved.out.y = kept.out.y;  // the rows so far are the parent's
        moved.out.heading = kept.out.heading;
        moved.fast = kept.fast;  // the slow branch's y is in the road frame: kept as it is
        moved.slow_started = kept.slow_started;
        moved.slow = kept.slow;
        moved.since = kept.since;
        const double shift = lane_center(kept.lane, lane_width) - lane_center(lane, lane_width);
        const Bounds ey = add(Bounds{kept.e.lower(0), kept.e.upper(0)}, shift);
        moved.e = Box(Eigen::Vector2d(ey[0], kept.e.lower(1)), Eigen::Vector2d(ey[1], kept.e.upper(1)));
        next.push_back(std::move(moved));
      }
    }
    for (ModeRun& m : next) m.out.lanes.push_back(m.lane);
    modes = std::move(next);
  };
  if (is_decision(0.0)) reanchor();
  for (ModeRun& m : modes) record(0, m, {m.e.lower(0), m.e.upper(0)}, heading0);
  TimeSeries& lo = scratch.lo;  // one piece's rows
  TimeSeries& hi = scratch.hi;
  lpvbox::detail::FixedSizePolytope& set = scratch.set;  // a piece's admissible set
  Box& rate_box = scratch.rate_box;              // e with w = v psi
  rate_box.lower.resize(2);
  rate_box.upper.resize(2);
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const double a = breaks[b], z = breaks[b + 1];
    if (b > 0 && is_decision(a)) reanchor();
    const auto first = static_cast<std::size_t>(std::floor(a));
    const auto last = static_cast<std::size_t>(std::ceil(z));  // steps first..last-1 cover [a, z]
    Bounds speed{INFINITY, -INFINITY};
    for (std::size_t k = first; k < last; ++k) speed = hull(speed, own.v_tube[k]);
    const bool integer_chunk = a == std::floor(a) && z == std::floor(z);
    // Whether the end of step j of the chunk is a grid point: every one of an integer chunk
    // (a + j, a integral), else the chunk's one step ends at z.
    const bool ends_on_grid = integer_chunk || z == std::floor(z);
    const Eigen::Index chunk_steps = integer_chunk ? static_cast<Eigen::Index>(z - a) : 1;
    const double chunk_dt = integer_chunk ? options.dt : (z - a) * options.dt;
    // The fast branch (speed >= lateral_min_speed throughout) runs the LPV form, which divides
    // by v, with the speed in fast_speed; it is empty once the speed bound is below.
    const double min_speed = options.lateral_min_speed;
    // Without an acceleration bound the slow branch grows at the tube's top speed anyway, and
    // the LPV form over [min_speed, v_hi] diverges: the fast branch ends at the first drop.
    const bool fast_possible =
        speed[1] >= min_speed && (std::isfinite(options.max_acceleration) || speed[0] >= min_speed);
    const Bounds fast_speed{std::max(speed[0], min_speed), speed[1]};
    // The piece's certified rate depends on its speed interval only: both forms share it
    // (`decays`, filled by the first form that runs, one entry per piece).
    if (decays.size() == b) {
      decays.push_back(form != nullptr && fast_possible
                           ? certified_decay(*form, options.theta.theta4_theta5,
                                             damping_interval(fast_speed, options))
                           : -INFINITY);
    }
    const double decay = decays[b];
    // The piece depends on the speed interval only (A0 and the options fixed): the lanes share
    // it, looked up at the first mode that needs it (and vehicles with the same interval).
    const PolytopicPredictor* piece = nullptr;
    // The fast branch of mode m over the chunk: rows 0..chunk_steps-1 of lo / hi, the ends of
    // its steps (the start is m.e), for the trajectories with the speed in fast_speed.
    const auto run_fast = [&](ModeRun& m) {
      Box& e = m.e;
      std::optional<lpvbox::detail::FixedBasisRunner>& runner = m.runner;
      const bool invariant = options.theta_constant && fast_speed[0] == fast_speed[1];
      if (options.method == Method::novel || (options.method == Method::subdivision && !invariant)) {
        if (!transform) {
          scratch.A0 = A0;  // no reallocation after the first run
          // The lateral model bounds its oscillatory pieces itself (docs/highway.md): static
          // coordinates only.
          transform = cache->prediction.metzler_transform(scratch.A0, {.time_varying = false});
        }
        if (!runner) {
          runner.emplace(transform, e, cache->prediction.integrator(options.integrator, 2),
                               options.integrator, lateral_hint);
        }
        if (piece == nullptr) {
          piece = &cache->lateral.get(
              A0, fast_speed, rate_form,
              {half_width, options.theta.theta5[0], options.theta.theta5[1],
               options.theta.theta4_theta5[0], options.theta.theta4_theta5[1], sinc_low},
              [&](lpvbox::detail::FixedBasisPiece& storage) -> const PolytopicPredictor& {
                return storage.build(
                    transform, A0,
                    lateral_polytope(lateral_form(fast_speed, options, rate_form, scale, sinc_low),
                                     set),
                    input, options.aggregation, options.integrator, lateral_hint);
              });
        }
        // Rows 0..chunk_steps-1 of lo / hi: the ends of the steps (the start is e).
        lo.resize(chunk_steps, 2);
        hi.resize(chunk_steps, 2);
        if (!runner->advance(*piece, chunk_dt, chunk_steps, lo, hi)) {
          throw NumericalError("the lateral bounds overflowed to infinity");
        }
      } else {
        runner.reset();
        const LpvSystem system = system_of(fast_speed, e);
        detail::ModelRun run = detail::run_model(system, options, invariant, chunk_dt, chunk_steps, &cache->prediction);
        lo = run.lower.bottomRows(chunk_steps);
        hi = run.upper.bottomRows(chunk_steps);
      }
      if (form != nullptr) {
        // W moves monotonically from its start towards its limit on the piece: the larger of
        // its two end bounds holds at every step of the piece.
        // In the spec's form, w = v psi with v in the piece's fast speed interval (at its start
        // too).
        rate_box.lower = e.lower;
        rate_box.upper = e.upper;
        if (!rate_form) {
          const Bounds w = detail::multiply(fast_speed, {e.lower(1), e.upper(1)});
          rate_box.lower(1) = w[0];
          rate_box.upper(1) = w[1];
        } else {
          rate_box.lower(1) = e.lower(1) * scale;  // w = scale u, exact
          rate_box.upper(1) = e.upper(1) * scale;
        }
        const double start = std::min(m.level, level_of(*form, rate_box));
        const double elapsed = static_cast<double>(chunk_steps) * chunk_dt;
        m.level = level_after(start, decay, gain, {rounding::down(elapsed), rounding::up(elapsed)});
        const double w = std::max(start, m.level);
        // |e_j| <= W sqrt((P^-1)_jj); in the spec's form |psi| = |w| / v <= that / v_lo.
        const double r0 = rounding::up(w * form->radius(0));
        // In the rate form |u| = |w| / scale (exact).
        const double r1 = rate_form
                              ? rounding::up(w * form->radius(1)) / scale
                              : rounding::up(rounding::up(w * form->radius(1)) / fast_speed[0]);
        for (Eigen::Index j = 0; j < chunk_steps; ++j) {  // (cwiseMax is std::max per entry)
          lo(j, 0) = std::max(lo(j, 0), -r0);
          hi(j, 0) = std::min(hi(j, 0), r0);
          lo(j, 1) = std::max(lo(j, 1), -r1);
          hi(j, 1) = std::min(hi(j, 1), r1);
        }
      }
    };
    for (ModeRun& m : modes) {
      Box& e = m.e;
      std::optional<lpvbox::detail::FixedBasisRunner>& runner = m.runner;
      const Bounds start_y{e.lower(0), e.upper(0)};  // the fast box at the chunk's start
      const bool fast = m.fast && fast_possible;
      if (fast)
        run_fast(m);
      else {
        runner.reset();
        m.level = INFINITY;
      }
      for (Eigen::Index j = 1; j <= chunk_steps; ++j) {
        const std::size_t k = first + static_cast<std::size_t>(j - 1);  // the step's tube row
        const double at = integer_chunk ? a + static_cast<double>(j) : z;
        // Trajectories whose speed may drop below min_speed on this step leave the fast
        // branch from its box at the step's start; all of them when the branch ends here.
        const bool drop = !(own.v_tube[k][0] >= min_speed);
        if (j == 1 ? m.fast && (drop || !fast) : fast && drop) {
          const Bounds ey = j == 1 ? start_y : Bounds{lo(j - 2, 0), hi(j - 2, 0)};
          m.slow = hull(m.slow, add(ey, lane_center(m.lane, lane_width)));
          if (!m.slow_started) m.since = integer_chunk ? a + static_cast<double>(j - 1) : a;
          m.slow_started = true;
        }
        if (m.slow_started) {
          // |dy/dt| <= |v| + omega_y whatever the heading, with v <= min_speed + a_max (dt + time
          // since the earliest step at whose start a trajectory was still fast: its speed was
          // >= min_speed at most dt before it dropped below).
          const double top = std::max(std::abs(own.v_tube[k][0]), std::abs(own.v_tube[k][1]));
          const double elapsed = rounding::up((at - m.since) * options.dt);
          const double slow_speed = std::min(
              top, rounding::up(min_speed +
                                rounding::up(options.max_acceleration * (options.dt + elapsed))));
          const double grow =
              rounding::up((slow_speed + options.omega_y) * chunk_dt * (1.0 + 1e-12));
          m.slow = {rounding::down(m.slow[0] - grow), rounding::up(m.slow[1] + grow)};
        }
        if (!ends_on_grid) continue;
        const auto kk = static_cast<std::size_t>(at);
        if (fast)
          record(kk, m, {lo(j - 1, 0), hi(j - 1, 0)}, heading_of(kk, {lo(j - 1, 1), hi(j - 1, 1)}));
        if (m.slow_started) {
          m.out.y[kk] = fast ? hull(m.out.y[kk], m.slow) : m.slow;
          m.out.heading[kk] = {-std::numbers::pi, std::numbers::pi};  // only known to be an angle
        }
      }
      m.fast = fast;
      if (fast) {
        e.lower = lo.row(chunk_steps - 1).transpose();
        e.upper = hi.row(chunk_steps - 1).transpose();
      }
    }
  }
  LateralTrack out;
  out.modes.reserve(modes.size());
  for (ModeRun& m : modes) out.modes.push_back(std::move(m.out));
  return out;
}

}  // namespace

LateralTrack predict_lateral(const ObservedVehicle& vehicle, const LongitudinalTrack& own,
                             int lanes, double lane_width, const std::vector<double>& decisions,
                             const HighwayPredictionOptions& options,
                             PredictionWorkspace* workspace) {
  return detail::predict_lateral_on(
      vehicle, own, lanes, lane_width, decisions, options,
      workspace != nullptr ? &PredictionWorkspaceAccess::cache(*workspace, options) : nullptr);
}

LateralTrack detail::predict_lateral_on(const ObservedVehicle& vehicle,
                                        const LongitudinalTrack& own, int lanes, double lane_width,
                                        const std::vector<double>& decisions,
                                        const HighwayPredictionOptions& options,
                                        HighwayCache* cache, const LateralRemainder& remainder) {
  std::optional<detail::HighwayCache> local;
  if (cache == nullptr) cache = &local.emplace();
  std::vector<double>& decays = cache->lateral_scratch.decays;
  decays.clear();
  LateralTrack spec_form = predict_lateral_in(vehicle, own, lanes, lane_width, decisions, options,
                                              cache, false, decays, remainder);
  // The rate form needs the acceleration bound; it only helps when the speed is not known
  // exactly (a single speed value makes the spec's form exact in v). Both forms bound the same
  // trajectories, so their intersection does.
  Bounds speed{INFINITY, -INFINITY};
  for (const Bounds& v : own.v_tube) speed = hull(speed, v);
  // (An infinite remainder.y_rate turns the rate form off: the bicycle's fixed point does so
  // where its additive sin bound would cost more than the form gives.)
  if (std::isfinite(options.max_acceleration) && speed[0] < speed[1] &&
      remainder.y_rate < INFINITY) {
    const LateralTrack rate = predict_lateral_in(vehicle, own, lanes, lane_width, decisions,
                                                 options, cache, true, decays, remainder);
    LPVBOX_DEMAND(rate.modes.size() == spec_form.modes.size());
    for (std::size_t j = 0; j < spec_form.modes.size(); ++j) {  // the same hypotheses, in order
      LateralMode& mode = spec_form.modes[j];
      const LateralMode& other = rate.modes[j];
      for (std::size_t k = 0; k < mode.y.size(); ++k) {
        for (auto [out, by] : {std::pair{&mode.y[k], &other.y[k]},
                               std::pair{&mode.heading[k], &other.heading[k]}}) {
          (*out)[0] = std::max((*out)[0], (*by)[0]);
          (*out)[1] = std::min((*out)[1], (*by)[1]);
        }
      }
    }
  }
  hull_of_modes(spec_form);
  return spec_form;
}

void detail::hull_of_modes(LateralTrack& lateral) {
  if (lateral.modes.size() == 1) {  // the common case; the same rows as the loop gives
    lateral.y = lateral.modes.front().y;
    lateral.heading = lateral.modes.front().heading;
    return;
  }
  const std::size_t count = lateral.modes.front().y.size();
  lateral.y.assign(count, Bounds{INFINITY, -INFINITY});
  lateral.heading.assign(count, Bounds{INFINITY, -INFINITY});
  for (const LateralMode& mode : lateral.modes) {
    for (std::size_t k = 0; k < count; ++k) {
      lateral.y[k] = hull(lateral.y[k], mode.y[k]);
      lateral.heading[k] = hull(lateral.heading[k], mode.heading[k]);
    }
  }
}

}  // namespace lpvbox::highway
