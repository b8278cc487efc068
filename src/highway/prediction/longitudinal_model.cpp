#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "highway_cache.hpp"
#include "model_run.hpp"
#include "predictions_on_cache.hpp"
#include "rounded_intervals.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace lpvbox::highway {

using detail::add;
using detail::grid_time;
using detail::hull;
using detail::multiply;
using detail::multiply_nonnegative;

LongitudinalTrack ego_track(const EgoPlan& plan, Eigen::Index steps, double dt, double max_acceleration) {
  const auto count = static_cast<std::size_t>(steps + 1);
  if (plan.states.size() < count) {
    throw InputError("ego.states: expected at least " + std::to_string(count) +
                     " states (one per step of the horizon), got " + std::to_string(plan.states.size()));
  }
  LongitudinalTrack track;
  track.x.resize(count);
  track.v.resize(count);
  track.x_tube.resize(count - 1);
  track.v_tube.resize(count - 1);
  const double pad = rounding::up(max_acceleration * dt * 0.5 * (1.0 + 1e-12));
  for (std::size_t k = 0; k < count; ++k) {
    track.x[k] = {plan.states[k].x, plan.states[k].x};
    track.v[k] = {plan.states[k].v, plan.states[k].v};
    if (k == 0) continue;
    track.x_tube[k - 1] = hull(track.x[k - 1], track.x[k]);
    const Bounds v = hull(track.v[k - 1], track.v[k]);
    track.v_tube[k - 1] = {rounding::down(v[0] - pad), rounding::up(v[1] + pad)};
  }
  return track;
}

namespace {

/// The parts of a LongitudinalSystem, before its LpvSystem is built: A, the affine terms, the
/// input and the initial box (B = I), and the frame.
struct LongitudinalParts {
  Eigen::Matrix2d A;
  std::vector<lpvbox::detail::AffineTerm2> affine;
  std::optional<InputBounds> input;  // always set
  Box x0;
  double p0 = 0.0, p_rate = 0.0, v0 = 0.0;
  InteractionTerms terms;
  bool saturation = false;
};

LongitudinalParts longitudinal_parts(const ObservedVehicle& vehicle,
                                     const std::vector<const LongitudinalTrack*>& fronts,
                                     Eigen::Index steps, const HighwayPredictionOptions& options,
                                     const std::vector<std::vector<char>>& present,
                                     const std::vector<double>& lag_rate = {}) {
  const double dt = options.dt;
  const double v0 = vehicle.desired_speed;
  const double d0 = options.jam_distance, T = options.time_gap;
  const ThetaBox& th = options.theta;
  const Bounds x_init = add({vehicle.state.x, vehicle.state.x},
                            Bounds{-vehicle.observation_error.x, vehicle.observation_error.x});
  const Bounds v_init = add({vehicle.state.v, vehicle.state.v},
                            Bounds{-vehicle.observation_error.v, vehicle.observation_error.v});
  for (const auto* f : fronts) {
    LPVBOX_DEMAND(f != nullptr && f->x_tube.size() == static_cast<std::size_t>(steps));
  }
  LPVBOX_DEMAND(present.empty() || present.size() == fronts.size());
  for (const auto& mask : present) LPVBOX_DEMAND(mask.empty() || mask.size() == static_cast<std::size_t>(steps));
  // present[f][k]: front f may be the front vehicle on step k (empty: on every step).
  const auto is_present = [&](std::size_t f, std::size_t k) {
    return present.empty() || present[f].empty() || present[f][k] != 0;
  };
  const auto present_throughout = [&](std::size_t f) {
    return present.empty() || present[f].empty() ||
           std::all_of(present[f].begin(), present[f].end(), [](char c) { return c != 0; });
  };
  // A-priori upper bounds of the true motion: the interaction terms are <= 0 and the speed
  // carries no disturbance, so v(t) <= v_max = max(v(0), v0) and
  // x(t) <= x(0) + (v_max + omega_x) t.
  const double v_max = std::max(v_init[1], v0);
  const auto k_count = static_cast<std::size_t>(steps);
  const auto x_max_at = [&](std::size_t k) {
    return rounding::up(x_init[1] + (v_max + options.omega_x) *
                                        grid_time(static_cast<Eigen::Index>(k), dt)[1] *
                                        (1.0 + 1e-15));
  };
  // Per front vehicle and step: may each term be active (nonzero) there?
  // min(v_f - v, 0) < 0 requires v_f < v <= v_max.
  // (Neither term exists on a step where f cannot be the front vehicle.)
  const auto speed_active = [&](std::size_t f, std::size_t k) {
    return is_present(f, k) && fronts[f]->v_tube[k][0] < v_max;
  };
  // min(x_f - x - d0 - v T, 0) < 0 requires x_f < x + d0 + v T <= x_max + d0 + v_max T (the
  // bound per step once: it is asked for every front, twice).
  std::vector<double> reach(k_count);
  for (std::size_t k = 0; k < k_count; ++k) reach[k] = x_max_at(k + 1) + d0 + v_max * T + 1e-9;
  const auto distance_active = [&](std::size_t f, std::size_t k) {
    return is_present(f, k) && fronts[f]->x_tube[k][0] < reach[k];
  };
  // One pass over the fronts' tubes: which terms may act at all, the fronts whose distance
  // term may act on some step (`near`), and for the others, per step, the hull of the speed
  // tubes of those whose speed term may act there ([far_lo, far_hi]; empty: none). Most
  // candidates of a long lane scan are far ahead: for them only the speed term may act, and
  // each bound of that term is a monotone function of the same bound of the front's speed
  // tube (every rounded operation is monotone), so the hull of their terms is the term of
  // their tubes' hull, the same bits. A NaN makes the hull order-dependent: front by front,
  // as written, on that step.
  InteractionTerms terms;
  std::vector<std::size_t> near;
  std::vector<double> far_lo(k_count, INFINITY), far_hi(k_count, -INFINITY);
  std::vector<char> far_nan(k_count, 0);
  bool far_speed = false;
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    // (distance_active and speed_active with the front's rows and mask at hand)
    const char* mask = present.empty() || present[f].empty() ? nullptr : present[f].data();
    const Bounds* x_tube = fronts[f]->x_tube.data();
    const Bounds* v_tube = fronts[f]->v_tube.data();
    bool distance = false;
    for (std::size_t k = 0; k < k_count && !distance; ++k)
      distance = (mask == nullptr || mask[k] != 0) && x_tube[k][0] < reach[k];
    if (distance) {
      terms.distance = true;
      near.push_back(f);
      for (std::size_t k = 0; k < k_count && !terms.speed; ++k) terms.speed = speed_active(f, k);
      continue;
    }
    for (std::size_t k = 0; k < k_count; ++k) {
      if ((mask != nullptr && mask[k] == 0) || !(v_tube[k][0] < v_max)) continue;
      far_speed = true;
      // hull(): the lower bound is a number here (it compared), the upper may be NaN.
      far_lo[k] = v_tube[k][0] < far_lo[k] ? v_tube[k][0] : far_lo[k];
      far_hi[k] = far_hi[k] > v_tube[k][1] ? far_hi[k] : v_tube[k][1];
      far_nan[k] = static_cast<char>(far_nan[k] | (v_tube[k][1] != v_tube[k][1] ? 1 : 0));
    }
  }
  terms.speed = terms.speed || far_speed;
  // The moving frame p(t) = p0 + v_hat t: anchored at the desired position behind the nearest
  // front vehicle when the distance term may act (so that the large part of the gap error is a
  // state, coupled to eta_3 in A), at the vehicle's own desired motion otherwise. (Any p(t) is
  // sound; the anchor is a front that may be the front vehicle over the whole horizon, not an
  // overtaking ego that only may be on some steps.)
  double p0 = 0.5 * (x_init[0] + x_init[1]);
  double rate = v0;
  std::size_t anchor = fronts.size();
  for (std::size_t f = 0; f < fronts.size() && anchor == fronts.size(); ++f) {
    if (present_throughout(f)) anchor = f;
  }
  if (terms.distance && anchor < fronts.size()) {
    const LongitudinalTrack& lead = *fronts[anchor];
    const double start = 0.5 * (lead.x.front()[0] + lead.x.front()[1]);
    const double end = 0.5 * (lead.x.back()[0] + lead.x.back()[1]);
    rate = (end - start) / (static_cast<double>(steps) * dt);
    p0 = start - d0 - v0 * T;
  }
  // Input d = [omega_x + v0 - v_hat, e(t)], B = I.
  const Bounds d1 = add(Bounds{-options.omega_x, options.omega_x}, v0 - rate);
  const Bounds d1_out{rounding::down(d1[0] - 4.0 * rounding::unit * (std::abs(v0) + std::abs(rate))),
                      rounding::up(d1[1] + 4.0 * rounding::unit * (std::abs(v0) + std::abs(rate)))};
  LongitudinalParts out;
  if (fronts.empty()) {
    out.input =
        InputBounds::constant(Eigen::Vector2d(d1_out[0], 0.0), Eigen::Vector2d(d1_out[1], 0.0));
  } else {
    // e(t) on each step: the hull over the candidate front vehicles of
    // eta_2 (v_f - v0) + eta_3 (x_f - p(t) - d0 - v0 T), eta in [0, theta_max]. Sample k bounds
    // the steps on either side of t_k: linear interpolation between samples that both bound
    // step k's e bounds step k.
    const double offset = d0 + v0 * T;
    std::vector<double> times(k_count + 1);
    Eigen::MatrixXd lower(2, static_cast<Eigen::Index>(k_count + 1)),
        upper(2, static_cast<Eigen::Index>(k_count + 1));
    const auto centre = [&](std::size_t k) {
      return add(multiply(rate, grid_time(static_cast<Eigen::Index>(k), dt)), p0);
    };
    // The cos remainder lowers x' by up to lag_rate on each step: a sample bounds both of its
    // steps.
    const auto lag_at = [&](std::size_t k) {
      if (lag_rate.empty()) return 0.0;
      return std::max(k > 0 ? lag_rate[k - 1] : 0.0, k < k_count ? lag_rate[k] : 0.0);
    };
    const auto sample = [&](std::size_t k, const Bounds& ek) {
      times[k] = static_cast<double>(k) * dt;
      const auto c = static_cast<Eigen::Index>(k);
      const double lag = lag_at(k);
      lower.col(c) << (lag == 0.0 ? d1_out[0] : rounding::down(d1_out[0] - lag)), ek[0];
      upper.col(c) << d1_out[1], ek[1];
    };
    // Front f's term on step k; {0, 0} where neither acts.
    const auto term_of = [&](std::size_t f, std::size_t k, const Bounds& p) {
      Bounds term{0.0, 0.0};
      if (speed_active(f, k)) {
        const Bounds s = add(fronts[f]->v_tube[k], -v0);
        term = add(term, multiply_nonnegative({0.0, th.theta2[1]}, s));
      }
      if (distance_active(f, k)) {
        const Bounds s = add(add(fronts[f]->x_tube[k], Bounds{-p[1], -p[0]}), -offset);
        term = add(term, multiply_nonnegative({0.0, th.theta3[1]}, s));
      }
      return term;
    };
    Bounds centre_k = centre(0), e_before{0.0, 0.0};
    for (std::size_t k = 0; k < k_count; ++k) {
      const Bounds centre_next = centre(k + 1);
      const Bounds p = hull(centre_k, centre_next);
      // The hull of the terms over the fronts (the far ones at once, above).
      Bounds e{0.0, 0.0};
      bool nan = far_nan[k] != 0;
      for (std::size_t r = 0; r < near.size() && !nan; ++r) {
        const Bounds term = term_of(near[r], k, p);
        nan = term[0] != term[0] || term[1] != term[1];
        e = hull(e, term);
      }
      if (nan) {
        e = {0.0, 0.0};
        for (std::size_t f = 0; f < fronts.size(); ++f) e = hull(e, term_of(f, k, p));
      } else if (far_lo[k] <= far_hi[k]) {  // (some far front's speed term may act)
        e = hull(
            e, add(Bounds{0.0, 0.0}, multiply_nonnegative({0.0, th.theta2[1]},
                                                          add(Bounds{far_lo[k], far_hi[k]}, -v0))));
      }
      sample(k, k == 0 ? e : hull(e_before, e));
      e_before = e;
      centre_k = centre_next;
    }
    sample(k_count, e_before);
    out.input =
        InputBounds::piecewise_linear_columns(std::move(times), std::move(lower), std::move(upper));
  }
  // A(theta) = [[0, 1], [-eta3, -(theta1 + eta2 + eta3 T)]], affine in c = theta1 + eta2 and eta3.
  out.A << 0.0, 1.0, 0.0, 0.0;
  out.affine.reserve(2);
  Eigen::Matrix2d M_c;
  M_c << 0.0, 0.0, 0.0, -1.0;
  const double c_hi = terms.speed ? rounding::up(th.theta1[1] + th.theta2[1]) : th.theta1[1];
  // Saturation a = clip(u, -a_max, a_max) of the true controller u: clip(u) = gamma(t) u with
  // gamma = min(1, a_max / |u|) in (0, 1], so the saturated truth is the LPV system with
  // gamma theta1 in (0, theta1_max], gamma eta2 in [0, theta2_max], gamma eta3 in [0, theta3_max]
  // (the eta already include 0): the same model with theta1's lower bound replaced by 0 (the
  // input e(t) uses eta in [0, theta_max] already). Where no interaction term may act, the
  // speed moves monotonically towards v0, so |u| <= theta1_max max|v(0) - v0|: when that is
  // <= a_max the clip never acts, gamma = 1, and the bound stays (subdivision stays sound).
  const double a_max = options.max_acceleration;
  const double free_command =
      rounding::up(th.theta1[1] * std::max(std::abs(v_init[0] - v0), std::abs(v_init[1] - v0)) * (1.0 + 1e-15));
  const bool saturates =
      std::isfinite(a_max) && (terms.speed || terms.distance || !(free_command <= a_max));
  out.affine.push_back({"theta1+eta2", saturates ? 0.0 : th.theta1[0], c_hi, M_c});
  if (terms.distance) {
    Eigen::Matrix2d M_3;
    M_3 << 0.0, 0.0, -1.0, -T;
    out.affine.push_back({"eta3", 0.0, th.theta3[1], M_3});
  }
  const Bounds dx0 = add(x_init, -p0);
  const Bounds dv0 = add(v_init, -v0);
  out.x0 = Box(Eigen::Vector2d(dx0[0], dv0[0]), Eigen::Vector2d(dx0[1], dv0[1]));
  out.p0 = p0;
  out.p_rate = rate;
  out.v0 = v0;
  out.terms = terms;
  out.saturation = saturates;
  return out;
}

/// The LpvSystem of the parts.
LpvSystem lpv_system(const LongitudinalParts& parts, const ObservedVehicle& vehicle,
                     Eigen::Index steps, double dt) {
  std::vector<AffineTerm> affine;
  for (const lpvbox::detail::AffineTerm2& term : parts.affine) {
    affine.push_back({term.name, term.lower, term.upper, term.matrix});
  }
  LpvSystem system(UncertainDynamics::affine(parts.A, affine), Eigen::Matrix2d::Identity(),
                   *parts.input, parts.x0);
  system.name = "longitudinal-" + std::to_string(vehicle.id);
  system.state_names = {"x - p(t)", "v - v0"};
  system.dt = dt;
  system.horizon = static_cast<double>(steps) * dt;
  return system;
}

}  // namespace

LongitudinalSystem longitudinal_system(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options,
                                       const std::vector<std::vector<char>>& present) {
  const LongitudinalParts parts = longitudinal_parts(vehicle, fronts, steps, options, present);
  return {lpv_system(parts, vehicle, steps, options.dt),
          parts.p0,
          parts.p_rate,
          parts.v0,
          parts.terms,
          parts.saturation};
}

LongitudinalTrack predict_longitudinal(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options,
                                       PredictionWorkspace* workspace,
                                       const std::vector<std::vector<char>>& present) {
  return detail::predict_longitudinal_on(
      vehicle, fronts, steps, options,
      workspace != nullptr ? &PredictionWorkspaceAccess::cache(*workspace, options) : nullptr, present);
}

LongitudinalTrack detail::predict_longitudinal_on(
    const ObservedVehicle& vehicle, const std::vector<const LongitudinalTrack*>& fronts,
    Eigen::Index steps, const HighwayPredictionOptions& options, HighwayCache* cache,
    const std::vector<std::vector<char>>& present, const std::vector<double>& lag_rate) {
  LPVBOX_DEMAND(lag_rate.empty() || lag_rate.size() == static_cast<std::size_t>(steps));
  LongitudinalParts model = longitudinal_parts(vehicle, fronts, steps, options, present);
  // The lag of the cos remainder (issue 20) is part of the model's input where the position
  // enters the speed (a distance term); otherwise the speed is the LPV truth's and the lag is
  // applied to the x bounds afterwards (apply_lag).
  const bool lag_in_model = !lag_rate.empty() && model.terms.distance;
  if (lag_in_model) model = longitudinal_parts(vehicle, fronts, steps, options, present, lag_rate);
  // The clip's gamma(t) varies in time: subdivision is only sound where it cannot act.
  const bool invariant = options.theta_constant && !model.terms.speed && !model.terms.distance && !model.saturation;
  // The novel method runs in the cache's storage, without the LpvSystem (the same rows).
  const bool novel =
      options.method == Method::novel || (options.method == Method::subdivision && !invariant);
  const detail::ModelRun* kept = nullptr;
  if (novel && cache != nullptr) {
    kept =
        cache->longitudinal.run(model.A, model.affine, *model.input, model.x0, options.aggregation,
                                options.integrator, options.dt, steps, cache->prediction);
  }
  detail::ModelRun general;
  if (kept == nullptr) {
    general = detail::run_model(lpv_system(model, vehicle, steps, options.dt), options, invariant,
                                options.dt, steps, cache != nullptr ? &cache->prediction : nullptr);
  }
  const detail::ModelRun& run = kept != nullptr ? *kept : general;
  LongitudinalTrack track;
  track.method = run.method;
  track.position_feedback = model.terms.distance;
  const auto count = static_cast<std::size_t>(steps + 1);
  track.x.resize(count);
  track.v.resize(count);
  track.x_tube.resize(count - 1);
  track.v_tube.resize(count - 1);
  // Intersected with the a-priori bounds of the truth (both sound): the interaction terms are
  // <= 0 and the speed has no disturbance, so v(t) <= v_max = max(v(0), v0) and
  // x(t) <= x(0) + (v_max + omega_x) t.
  const double v_max = std::max(vehicle.state.v + vehicle.observation_error.v, model.v0);
  const auto x_cap = [&](const Bounds& time) {
    return rounding::up(vehicle.state.x + vehicle.observation_error.x +
                        (v_max + options.omega_x) * time[1] * (1.0 + 1e-15) + 1e-12);
  };
  const auto cap = [](Bounds b, double hi) {
    b[1] = std::min(b[1], hi);
    return b;
  };
  // With the saturation |v'| <= a_max (the true controller's clip):
  // v(t) in [v_lo(0) - a_max t, v_hi(0) + a_max t] and, integrating x' = v + omega_x,
  // x(t) in [x_lo(0) + (v_lo(0) - omega_x) t - a_max t^2/2, x_hi(0) + (v_hi(0) + omega_x) t + a_max t^2/2],
  // evaluated in outward-rounded interval arithmetic over the enclosure of t_k. On a step
  // [t_k, t_{k+1}] the hull of both ends bounds all of it: the speed bounds are affine in t,
  // the x lower bound concave (its minimum is at an end) and the x upper bound convex (its
  // maximum is at an end).
  const double a_max = options.max_acceleration;
  const bool saturated = std::isfinite(a_max);
  const Bounds x_init = add({vehicle.state.x, vehicle.state.x},
                            Bounds{-vehicle.observation_error.x, vehicle.observation_error.x});
  const Bounds v_init = add({vehicle.state.v, vehicle.state.v},
                            Bounds{-vehicle.observation_error.v, vehicle.observation_error.v});
  const auto a_priori = [&](const Bounds& time) {
    const Bounds dv = multiply(a_max, time);
    const Bounds dx = multiply(multiply(0.5 * a_max, time), time);
    const Bounds v{add({v_init[0], v_init[0]}, Bounds{-dv[1], -dv[0]})[0], add({v_init[1], v_init[1]}, dv)[1]};
    const Bounds x_lo =
        add(add(multiply(v_init[0] - options.omega_x, time), Bounds{-dx[1], -dx[0]}), x_init[0]);
    const Bounds x_hi = add(add(multiply(v_init[1] + options.omega_x, time), dx), x_init[1]);
    // v_init +- omega_x is rounded to nearest: widen by one ulp of the product's size.
    const double slack = 4.0 * rounding::unit * (std::abs(v_init[0]) + std::abs(v_init[1]) + options.omega_x) * time[1];
    return std::array<Bounds, 2>{Bounds{rounding::down(x_lo[0] - slack), rounding::up(x_hi[1] + slack)}, v};
  };
  const auto intersect = [](const Bounds& b, const Bounds& limit) {
    return Bounds{std::max(b[0], limit[0]), std::min(b[1], limit[1])};
  };
  std::array<Bounds, 2> prior_prev{};
  Bounds p_prev{};
  double lag = 0.0;  // L(t_k) = sum_{j<k} lag_rate[j] dt, rounded up: lowers the a-priori x bound
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    const Bounds time = grid_time(kk, options.dt);
    const Bounds p = add(multiply(model.p_rate, time), model.p0);  // p(t_k)
    const double x_hi = x_cap(time);
    track.x[k] = cap(add(Bounds{run.lower(kk, 0), run.upper(kk, 0)}, p), x_hi);
    track.v[k] = cap(add(Bounds{run.lower(kk, 1), run.upper(kk, 1)}, model.v0), v_max);
    if (k > 0) {
      track.x_tube[k - 1] =
          cap(add(Bounds{run.tube_lower(kk - 1, 0), run.tube_upper(kk - 1, 0)}, hull(p_prev, p)), x_hi);
      track.v_tube[k - 1] = cap(add(Bounds{run.tube_lower(kk - 1, 1), run.tube_upper(kk - 1, 1)}, model.v0), v_max);
    }
    if (saturated) {
      std::array<Bounds, 2> prior = a_priori(time);
      if (lag_in_model) {
        prior[0][0] = rounding::down(prior[0][0] - lag);
        if (k < lag_rate.size())
          lag = rounding::up(lag + rounding::up(lag_rate[k] * rounding::up(options.dt)));
      }
      track.x[k] = intersect(track.x[k], prior[0]);
      track.v[k] = intersect(track.v[k], prior[1]);
      if (k > 0) {
        track.x_tube[k - 1] = intersect(track.x_tube[k - 1], hull(prior_prev[0], prior[0]));
        track.v_tube[k - 1] = intersect(track.v_tube[k - 1], hull(prior_prev[1], prior[1]));
      }
      prior_prev = prior;
    }
    p_prev = p;
  }
  if (!lag_rate.empty() && !lag_in_model) apply_lag(track, lag_rate, options.dt);
  return track;
}

}  // namespace lpvbox::highway
