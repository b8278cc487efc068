#include <lpvbox/errors.hpp>
#include <lpvbox/highway/longitudinal_model.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "run_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox::highway {

using detail::add;
using detail::grid_time;
using detail::hull;
using detail::multiply;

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

LongitudinalSystem longitudinal_system(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options) {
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
  // A-priori upper bounds of the true motion: the interaction terms are <= 0 and the speed
  // carries no disturbance, so v(t) <= v_max = max(v(0), v0) and
  // x(t) <= x(0) + (v_max + omega_x) t.
  const double v_max = std::max(v_init[1], v0);
  const auto k_count = static_cast<std::size_t>(steps);
  std::vector<Bounds> grid(k_count + 1);  // [k dt], computed once per grid point
  for (std::size_t k = 0; k <= k_count; ++k) grid[k] = grid_time(static_cast<Eigen::Index>(k), dt);
  std::vector<double> x_max_at(k_count + 1);
  for (std::size_t k = 0; k <= k_count; ++k) {
    x_max_at[k] = rounding::up(x_init[1] + (v_max + options.omega_x) * grid[k][1] * (1.0 + 1e-15));
  }
  // Per front vehicle and step: may each term be active (nonzero) there?
  std::vector<std::vector<char>> speed_active(fronts.size(), std::vector<char>(k_count, 0));
  std::vector<std::vector<char>> distance_active(fronts.size(), std::vector<char>(k_count, 0));
  InteractionTerms terms;
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    for (std::size_t k = 0; k < k_count; ++k) {
      // min(v_f - v, 0) < 0 requires v_f < v <= v_max.
      speed_active[f][k] = fronts[f]->v_tube[k][0] < v_max;
      // min(x_f - x - d0 - v T, 0) < 0 requires x_f < x + d0 + v T <= x_max + d0 + v_max T.
      distance_active[f][k] = fronts[f]->x_tube[k][0] < x_max_at[k + 1] + d0 + v_max * T + 1e-9;
      terms.speed = terms.speed || speed_active[f][k];
      terms.distance = terms.distance || distance_active[f][k];
    }
  }
  // The moving frame p(t) = p0 + v_hat t: anchored at the desired position behind the nearest
  // front vehicle when the distance term may act (so that the large part of the gap error is a
  // state, coupled to eta_3 in A), at the vehicle's own desired motion otherwise.
  double p0 = 0.5 * (x_init[0] + x_init[1]);
  double rate = v0;
  if (terms.distance) {
    const LongitudinalTrack& lead = *fronts.front();
    const double start = 0.5 * (lead.x.front()[0] + lead.x.front()[1]);
    const double end = 0.5 * (lead.x.back()[0] + lead.x.back()[1]);
    rate = (end - start) / (static_cast<double>(steps) * dt);
    p0 = start - d0 - v0 * T;
  }
  // e(t) on each step: the hull over the candidate front vehicles of
  // eta_2 (v_f - v0) + eta_3 (x_f - p(t) - d0 - v0 T), eta in [0, theta_max].
  const double offset = d0 + v0 * T;
  std::vector<Bounds> e(k_count, Bounds{0.0, 0.0});
  std::vector<Bounds> centre(k_count + 1);
  for (std::size_t k = 0; k <= k_count; ++k) centre[k] = add(multiply({rate, rate}, grid[k]), p0);
  for (std::size_t k = 0; k < k_count; ++k) {
    const Bounds p = hull(centre[k], centre[k + 1]);
    for (std::size_t f = 0; f < fronts.size(); ++f) {
      Bounds term{0.0, 0.0};
      if (speed_active[f][k]) {
        const Bounds s = add(fronts[f]->v_tube[k], -v0);
        term = add(term, multiply({0.0, th.theta2[1]}, s));
      }
      if (distance_active[f][k]) {
        const Bounds s = add(add(fronts[f]->x_tube[k], Bounds{-p[1], -p[0]}), -offset);
        term = add(term, multiply({0.0, th.theta3[1]}, s));
      }
      e[k] = hull(e[k], term);
    }
  }
  // Input d = [omega_x + v0 - v_hat, e(t)], B = I.
  const Bounds d1 = add(Bounds{-options.omega_x, options.omega_x}, v0 - rate);
  const Bounds d1_out{rounding::down(d1[0] - 4.0 * rounding::unit * (std::abs(v0) + std::abs(rate))),
                      rounding::up(d1[1] + 4.0 * rounding::unit * (std::abs(v0) + std::abs(rate)))};
  InputBounds input = InputBounds::zero(2);
  if (fronts.empty()) {
    input = InputBounds::constant(Eigen::Vector2d(d1_out[0], 0.0), Eigen::Vector2d(d1_out[1], 0.0));
  } else {
    std::vector<double> times(k_count + 1);
    std::vector<Eigen::VectorXd> lower(k_count + 1), upper(k_count + 1);
    for (std::size_t k = 0; k <= k_count; ++k) {
      times[k] = static_cast<double>(k) * dt;
      // Linear interpolation between samples that both bound step k's tube bounds step k.
      const Bounds ek = k == 0 ? e[0] : k == k_count ? e[k - 1] : hull(e[k - 1], e[k]);
      lower[k] = Eigen::Vector2d(d1_out[0], ek[0]);
      upper[k] = Eigen::Vector2d(d1_out[1], ek[1]);
    }
    input = InputBounds::piecewise_linear(std::move(times), std::move(lower), std::move(upper));
  }
  // A(theta) = [[0, 1], [-eta3, -(theta1 + eta2 + eta3 T)]], affine in c = theta1 + eta2 and eta3.
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  std::vector<AffineTerm> affine;
  Eigen::Matrix2d M_c;
  M_c << 0.0, 0.0, 0.0, -1.0;
  const double c_hi = terms.speed ? rounding::up(th.theta1[1] + th.theta2[1]) : th.theta1[1];
  affine.push_back({"theta1+eta2", th.theta1[0], c_hi, M_c});
  if (terms.distance) {
    Eigen::Matrix2d M_3;
    M_3 << 0.0, 0.0, -1.0, -T;
    affine.push_back({"eta3", 0.0, th.theta3[1], M_3});
  }
  const Bounds dx0 = add(x_init, -p0);
  const Bounds dv0 = add(v_init, -v0);
  Box x0(Eigen::Vector2d(dx0[0], dv0[0]), Eigen::Vector2d(dx0[1], dv0[1]));
  LongitudinalSystem out{LpvSystem(UncertainDynamics::affine(A, affine), Eigen::Matrix2d::Identity(),
                                   std::move(input), std::move(x0)),
                         p0, rate, v0, terms};
  out.system.name = "longitudinal-" + std::to_string(vehicle.id);
  out.system.state_names = {"x - p(t)", "v - v0"};
  out.system.dt = dt;
  out.system.horizon = static_cast<double>(steps) * dt;
  return out;
}

LongitudinalTrack predict_longitudinal(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options,
                                       detail::HighwayCache* cache) {
  const LongitudinalSystem model = longitudinal_system(vehicle, fronts, steps, options);
  const bool invariant = options.theta_constant && !model.terms.speed && !model.terms.distance;
  const detail::ModelRun run = detail::run_model(model.system, options, invariant, options.dt, steps,
                                                 cache != nullptr ? &cache->prediction : nullptr);
  LongitudinalTrack track;
  track.method = run.method;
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
  Bounds p_prev{};
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    const Bounds time = grid_time(kk, options.dt);
    const Bounds p = add(multiply({model.p_rate, model.p_rate}, time), model.p0);  // p(t_k)
    const double x_hi = x_cap(time);
    track.x[k] = cap(add(Bounds{run.lower(kk, 0), run.upper(kk, 0)}, p), x_hi);
    track.v[k] = cap(add(Bounds{run.lower(kk, 1), run.upper(kk, 1)}, model.v0), v_max);
    if (k > 0) {
      track.x_tube[k - 1] =
          cap(add(Bounds{run.tube_lower(kk - 1, 0), run.tube_upper(kk - 1, 0)}, hull(p_prev, p)), x_hi);
      track.v_tube[k - 1] = cap(add(Bounds{run.tube_lower(kk - 1, 1), run.tube_upper(kk - 1, 1)}, model.v0), v_max);
    }
    p_prev = p;
  }
  return track;
}

}  // namespace lpvbox::highway
