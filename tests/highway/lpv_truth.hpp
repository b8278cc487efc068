#pragma once
// Test helper: the LPV truth of docs/highway.md, simulated independently of the predictor with
// RK4 on small sub-steps: every vehicle runs the same linear controller (exact min terms),
// saturated as the true controller (clip to [-a_max, a_max], options.max_acceleration), with
// its own admissible theta(t) (constant or switching), admissible disturbances, lane changes at
// the decision instants, and the ego on an exact constant-acceleration path.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

namespace lpvbox::highway::testing {

struct EgoPath {
  double x0 = 0.0, v0 = 0.0, a = 0.0;  // x(t) = x0 + v0 t + a t^2 / 2
  int lane = 0;
  int switch_step = -1;  // from this step on, target lane `switch_lane` (-1: never)
  int switch_lane = 0;
  double x(double t) const { return x0 + v0 * t + 0.5 * a * t * t; }
  double v(double t) const { return v0 + a * t; }
  int lane_at_step(long k) const { return switch_step >= 0 && k >= switch_step ? switch_lane : lane; }
};

struct TrueParameters {
  double theta1, theta2, theta3, theta5, k;  // k = theta4 theta5
};

struct TruthConfig {
  double switch_period = 0.0;   // theta redrawn every this [s]; 0: constant
  double noise_period = 0.05;   // omega redrawn every this [s]
  bool bang_bang = true;        // omega at +-max (else uniform)
  double substep = 1.0 / 300.0; // RK4 step bound [s]
};

/// Samples of the truth at the grid times: states[i][k] = [x, y, v, psi].
struct TruthRun {
  std::vector<std::vector<std::array<double, 4>>> states;
  double min_speed = INFINITY;
  bool order_changed = false;  // two vehicles (or a vehicle and the ego) swapped along x
  // Per vehicle: its target lane at t0, then after each decision instant of the horizon (the
  // `lanes` of the prediction's mode it follows).
  std::vector<std::vector<int>> lane_paths;
};

inline TrueParameters draw_parameters(std::mt19937_64& rng, const ThetaBox& box) {
  const auto u = [&](const Bounds& b) { return std::uniform_real_distribution<double>(b[0], b[1])(rng); };
  return {u(box.theta1), u(box.theta2), u(box.theta3), u(box.theta5), u(box.theta4_theta5)};
}

/// Simulates the truth from the vehicles' true initial states `initial` (x, y, v, psi) and true
/// target lanes `lanes0`, over `steps` steps of dt, starting at simulation time t0.
inline TruthRun simulate_truth(const TrafficSnapshot& snap, const std::vector<std::array<double, 4>>& initial,
                               const std::vector<int>& lanes0, const EgoPath* ego,
                               const HighwayPredictionOptions& o, long steps, const TruthConfig& cfg,
                               std::mt19937_64& rng) {
  const std::size_t n = snap.vehicles.size();
  const double w = snap.lane_width;
  // State per vehicle: x, v, ey (to the current target lane), epsi.
  std::vector<std::array<double, 4>> s(n);
  std::vector<int> lane = lanes0;
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = {initial[i][0], initial[i][2], initial[i][1] - lane[i] * w, initial[i][3]};
  }
  std::vector<TrueParameters> theta(n);
  for (auto& t : theta) t = draw_parameters(rng, o.theta);
  std::vector<std::array<double, 2>> omega(n, {0.0, 0.0});
  const auto draw_noise = [&]() {
    for (auto& om : omega) {
      if (cfg.bang_bang) {
        om = {std::bernoulli_distribution(0.5)(rng) ? o.omega_x : -o.omega_x,
              std::bernoulli_distribution(0.5)(rng) ? o.omega_y : -o.omega_y};
      } else {
        om = {std::uniform_real_distribution<double>(-o.omega_x, o.omega_x)(rng),
              std::uniform_real_distribution<double>(-o.omega_y, o.omega_y)(rng)};
      }
    }
  };
  draw_noise();
  // Events (relative times): grid, decisions, theta switches, noise redraws.
  const double H = static_cast<double>(steps) * o.dt;
  std::vector<double> events;
  for (long k = 0; k <= steps; ++k) events.push_back(static_cast<double>(k) * o.dt);
  std::vector<double> decisions;
  for (double m = std::ceil(snap.t0 / o.decision_period - 1e-9);; m += 1.0) {
    const double tau = m * o.decision_period - snap.t0;
    if (tau < -1e-12) continue;
    if (tau >= H - 1e-12) break;
    decisions.push_back(std::max(tau, 0.0));
  }
  events.insert(events.end(), decisions.begin(), decisions.end());
  std::vector<double> redraws, switches;
  for (long m = 1; static_cast<double>(m) * cfg.noise_period < H; ++m) redraws.push_back(static_cast<double>(m) * cfg.noise_period);
  if (cfg.switch_period > 0.0) {
    for (long m = 1; static_cast<double>(m) * cfg.switch_period < H; ++m) switches.push_back(static_cast<double>(m) * cfg.switch_period);
  }
  events.insert(events.end(), redraws.begin(), redraws.end());
  events.insert(events.end(), switches.begin(), switches.end());
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
               events.end());
  const auto at = [](const std::vector<double>& list, double t) {
    return std::any_of(list.begin(), list.end(), [&](double v) { return std::abs(v - t) < 1e-12; });
  };

  TruthRun out;
  out.states.assign(n, {});
  out.lane_paths.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.lane_paths[i] = {lanes0[i]};
  const auto record = [&]() {
    for (std::size_t i = 0; i < n; ++i) {
      out.states[i].push_back({s[i][0], lane[i] * w + s[i][2], s[i][1], s[i][3]});
      out.min_speed = std::min(out.min_speed, s[i][1]);
    }
  };
  // Front of each vehicle: nearest ahead with the same target lane (ego included), fixed over a
  // sub-step (lanes change only at decision instants, and the order is checked).
  struct Front {
    int index = -1;  // vehicle index, or -2 for the ego
  };
  const auto fronts = [&](double t, long k) {
    std::vector<Front> f(n);
    for (std::size_t i = 0; i < n; ++i) {
      double best = INFINITY;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || lane[j] != lane[i] || !(s[j][0] > s[i][0]) || s[j][0] >= best) continue;
        best = s[j][0];
        f[i].index = static_cast<int>(j);
      }
      if (ego != nullptr && ego->lane_at_step(k) == lane[i] && ego->x(t) > s[i][0] && ego->x(t) < best) {
        f[i].index = -2;
      }
    }
    return f;
  };
  const auto rate = [&](const std::vector<std::array<double, 4>>& st, double t, const std::vector<Front>& f) {
    std::vector<std::array<double, 4>> d(n);
    for (std::size_t i = 0; i < n; ++i) {
      const TrueParameters& p = theta[i];
      const double v = st[i][1], x = st[i][0];
      double a = p.theta1 * (snap.vehicles[i].desired_speed - v);
      if (f[i].index != -1) {
        const double xf = f[i].index == -2 ? ego->x(t) : st[static_cast<std::size_t>(f[i].index)][0];
        const double vf = f[i].index == -2 ? ego->v(t) : st[static_cast<std::size_t>(f[i].index)][1];
        a += p.theta2 * std::min(vf - v, 0.0) + p.theta3 * std::min(xf - x - o.jam_distance - v * o.time_gap, 0.0);
      }
      a = std::clamp(a, -o.max_acceleration, o.max_acceleration);  // the true controller's clip
      d[i] = {v + omega[i][0], a, v * st[i][3] + omega[i][1], -(p.k / v) * st[i][2] - p.theta5 * st[i][3]};
    }
    return d;
  };
  const auto change_lanes = [&]() {
    for (std::size_t i = 0; i < n; ++i) {
      if (!snap.vehicles[i].lane_changes) {
        out.lane_paths[i].push_back(lane[i]);
        continue;
      }
      const int move = std::uniform_int_distribution<int>(-1, 1)(rng);
      const int next = lane[i] + move;
      if (next < 0 || next >= snap.lanes) continue;
      s[i][2] += (lane[i] - next) * w;  // re-expressed in the new lane's frame
      lane[i] = next;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (snap.vehicles[i].lane_changes) out.lane_paths[i].push_back(lane[i]);
    }
  };
  record();
  if (at(decisions, 0.0)) change_lanes();
  long k = 0;
  double t = 0.0;
  for (std::size_t e = 1; e < events.size(); ++e) {
    const double t1 = events[e];
    if (t1 - t > 1e-12) {
      const long pieces = static_cast<long>(std::ceil((t1 - t) / cfg.substep));
      const double h = (t1 - t) / static_cast<double>(pieces);
      for (long q = 0; q < pieces; ++q) {
        const double ts = t + static_cast<double>(q) * h;
        const std::vector<Front> f = fronts(ts, k);
        const auto axpy = [&](const std::vector<std::array<double, 4>>& d, double c) {
          std::vector<std::array<double, 4>> r = s;
          for (std::size_t i = 0; i < n; ++i) {
            for (int c4 = 0; c4 < 4; ++c4) r[i][static_cast<std::size_t>(c4)] += c * d[i][static_cast<std::size_t>(c4)];
          }
          return r;
        };
        const auto k1 = rate(s, ts, f);
        const auto k2 = rate(axpy(k1, h / 2), ts + h / 2, f);
        const auto k3 = rate(axpy(k2, h / 2), ts + h / 2, f);
        const auto k4 = rate(axpy(k3, h), ts + h, f);
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t c4 = 0; c4 < 4; ++c4) {
            s[i][c4] += h / 6 * (k1[i][c4] + 2 * k2[i][c4] + 2 * k3[i][c4] + k4[i][c4]);
          }
        }
      }
      t = t1;
    }
    // Order along x.
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if ((initial[i][0] < initial[j][0]) != (s[i][0] < s[j][0])) out.order_changed = true;
      }
      if (ego != nullptr && (initial[i][0] < ego->x0) != (s[i][0] < ego->x(t))) out.order_changed = true;
    }
    // What happens at t.
    if (std::abs(t - static_cast<double>(k + 1) * o.dt) < 1e-9) {
      ++k;
      record();
    }
    if (at(decisions, t)) change_lanes();
    if (at(switches, t)) {
      for (auto& th : theta) th = draw_parameters(rng, o.theta);
    }
    if (at(redraws, t)) draw_noise();
  }
  return out;
}

}  // namespace lpvbox::highway::testing
