#include <lpvbox/errors.hpp>
#include <lpvbox/highway/lane_frames.hpp>
#include <lpvbox/highway/lateral_model.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "run_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace lpvbox::highway {

using detail::add;
using detail::hull;

LpvSystem lateral_system(const Bounds& speed, const Box& e0, const HighwayPredictionOptions& options) {
  LPVBOX_DEMAND(speed[0] > 0.0 && speed[0] <= speed[1]);
  const ThetaBox& th = options.theta;
  Eigen::Matrix2d M_v, M_q, M_5;
  M_v << 0.0, 1.0, 0.0, 0.0;
  M_q << 0.0, 0.0, -1.0, 0.0;
  M_5 << 0.0, 0.0, 0.0, -1.0;
  // q = theta4 theta5 / v over the box, rounded outward.
  const double q_lo = rounding::down(th.theta4_theta5[0] / speed[1]);
  const double q_hi = rounding::up(th.theta4_theta5[1] / speed[0]);
  const std::vector<AffineTerm> terms{{"v", speed[0], speed[1], M_v},
                                      {"theta4*theta5/v", q_lo, q_hi, M_q},
                                      {"theta5", th.theta5[0], th.theta5[1], M_5}};
  LpvSystem system(UncertainDynamics::affine(Eigen::Matrix2d::Zero(), terms), Eigen::Matrix2d::Identity(),
                   InputBounds::constant(Eigen::Vector2d(-options.omega_y, 0.0),
                                         Eigen::Vector2d(options.omega_y, 0.0)),
                   e0);
  system.name = "lateral";
  system.state_names = {"y - y_L", "psi - psi_L"};
  return system;
}

LateralTrack predict_lateral(const ObservedVehicle& vehicle, const LongitudinalTrack& own, int lanes,
                             double lane_width, const std::vector<double>& decisions,
                             const HighwayPredictionOptions& options, detail::HighwayCache* cache) {
  std::optional<detail::HighwayCache> local;
  if (cache == nullptr) cache = &local.emplace();
  const Eigen::Index steps = static_cast<Eigen::Index>(own.x_tube.size());
  const auto count = static_cast<std::size_t>(steps + 1);
  const auto n_lanes = static_cast<std::size_t>(lanes);
  // Per lane: the box of e = [y - y_L, psi - psi_L] of the trajectories that track lane L now.
  std::vector<std::optional<Box>> box(n_lanes);
  const VehicleState& err = vehicle.observation_error;
  for (const int lane : followed_lanes(vehicle.target_lane, options.lane_model, lanes)) {
    const double yl = lane_center(lane, lane_width);
    const Bounds ey = add(Bounds{vehicle.state.y - err.y, vehicle.state.y + err.y}, -yl);
    box[static_cast<std::size_t>(lane)] =
        Box(Eigen::Vector2d(ey[0], vehicle.state.heading - err.heading),
            Eigen::Vector2d(ey[1], vehicle.state.heading + err.heading));
  }
  // Sub-horizon breakpoints (in steps): every lateral_refresh_steps, and the decision instants.
  std::vector<double> breaks;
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

  LateralTrack out;
  out.y.assign(count, Bounds{INFINITY, -INFINITY});
  out.heading.assign(count, Bounds{INFINITY, -INFINITY});
  const auto record = [&](std::size_t k, std::size_t lane, const Bounds& ey, const Bounds& epsi) {
    out.y[k] = hull(out.y[k], add(ey, lane_center(static_cast<int>(lane), lane_width)));
    out.heading[k] = hull(out.heading[k], epsi);  // straight road: psi_L = 0
  };
  // Novel method: one fixed basis per lane for the whole horizon (no wrapping at refreshes), with
  // the centre A0 at the middle of the parameter box over the whole horizon.
  std::vector<std::optional<detail::FixedBasisRunner>> runner(n_lanes);
  std::shared_ptr<const MetzlerTransform> transform;  // of A0, shared by every lane's runner
  Eigen::Matrix2d A0;
  {
    Bounds all{INFINITY, -INFINITY};
    for (const Bounds& v : own.v_tube) all = hull(all, v);
    all = {std::max(all[0], options.lateral_min_speed), std::max(all[1], options.lateral_min_speed)};
    const double v_mid = 0.5 * (all[0] + all[1]);
    const double q_mid = 0.5 * (options.theta.theta4_theta5[0] / all[1] + options.theta.theta4_theta5[1] / all[0]);
    const double t5_mid = 0.5 * (options.theta.theta5[0] + options.theta.theta5[1]);
    A0 << 0.0, v_mid, -q_mid, -t5_mid;
  }
  const Box input(Eigen::Vector2d(-options.omega_y, 0.0), Eigen::Vector2d(options.omega_y, 0.0));
  const auto reanchor = [&]() {
    // A switch to a neighbouring lane: e in the new frame is e + (y_old - y_new, 0).
    std::vector<std::optional<Box>> next = box;
    for (std::size_t lane = 0; lane < n_lanes; ++lane) {
      for (const int delta : {-1, 1}) {
        const int from = static_cast<int>(lane) + delta;
        if (from < 0 || from >= lanes || !box[static_cast<std::size_t>(from)]) continue;
        const Box& b = *box[static_cast<std::size_t>(from)];
        const double shift = lane_center(from, lane_width) - lane_center(static_cast<int>(lane), lane_width);
        const Bounds ey = add(Bounds{b.lower(0), b.upper(0)}, shift);
        Box moved(Eigen::Vector2d(ey[0], b.lower(1)), Eigen::Vector2d(ey[1], b.upper(1)));
        if (!next[lane]) {
          next[lane] = moved;
        } else {
          next[lane]->lower = next[lane]->lower.cwiseMin(moved.lower);
          next[lane]->upper = next[lane]->upper.cwiseMax(moved.upper);
        }
      }
    }
    box = std::move(next);
    for (auto& r : runner) r.reset();  // the boxes changed: new runs from them
  };
  if (is_decision(0.0)) reanchor();
  for (std::size_t lane = 0; lane < n_lanes; ++lane) {
    if (box[lane]) record(0, lane, {box[lane]->lower(0), box[lane]->upper(0)}, {box[lane]->lower(1), box[lane]->upper(1)});
  }
  bool kinematic = false;
  TimeSeries lo, hi;  // one piece's rows, reused
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const double a = breaks[b], z = breaks[b + 1];
    if (b > 0 && is_decision(a)) reanchor();
    const auto first = static_cast<std::size_t>(std::floor(a));
    const auto last = static_cast<std::size_t>(std::ceil(z));  // steps first..last-1 cover [a, z]
    Bounds speed{INFINITY, -INFINITY};
    for (std::size_t k = first; k < last; ++k) speed = hull(speed, own.v_tube[k]);
    const bool integer_chunk = a == std::floor(a) && z == std::floor(z);
    const Eigen::Index chunk_steps = integer_chunk ? static_cast<Eigen::Index>(z - a) : 1;
    const double chunk_dt = integer_chunk ? options.dt : (z - a) * options.dt;
    kinematic = kinematic || !(speed[0] >= options.lateral_min_speed);
    for (std::size_t lane = 0; lane < n_lanes; ++lane) {
      if (!box[lane]) continue;
      Box& e = *box[lane];
      if (kinematic) {
        runner[lane].reset();
        // |dy/dt| <= |v| + omega_y whatever the heading; the heading is only known to be an angle.
        const double rate = std::max(std::abs(speed[0]), std::abs(speed[1])) + options.omega_y;
        for (Eigen::Index j = 1; j <= chunk_steps; ++j) {
          const double grow = rounding::up(rate * chunk_dt * static_cast<double>(j) * (1.0 + 1e-12));
          const Bounds ey{rounding::down(e.lower(0) - grow), rounding::up(e.upper(0) + grow)};
          const double at = integer_chunk ? a + static_cast<double>(j) : z;
          if (at == std::floor(at)) record(static_cast<std::size_t>(at), lane, ey, {-std::numbers::pi, std::numbers::pi});
          if (j == chunk_steps) {
            e.lower = Eigen::Vector2d(ey[0], -std::numbers::pi);
            e.upper = Eigen::Vector2d(ey[1], std::numbers::pi);
          }
        }
        continue;
      }
      const bool invariant = options.theta_constant && speed[0] == speed[1];
      if (options.method == Method::novel || (options.method == Method::subdivision && !invariant)) {
        if (!transform) transform = cache->prediction.metzler_transform(A0);
        if (!runner[lane]) {
          runner[lane].emplace(transform, A0, e, cache->prediction.integrator(options.integrator, 2),
                               options.integrator);
        }
        // The piece depends on the speed interval only (A0 and the options fixed): lanes and
        // vehicles with the same interval share it.
        const PolytopicPredictor& piece = cache->lateral.get(A0, speed, [&] {
          const LpvSystem system = lateral_system(speed, e, options);
          return detail::make_fixed_basis_piece(*transform, A0, system.dynamics(), input, options.aggregation,
                                                options.integrator == IntegratorKind::guaranteed);
        });
        // Rows 0..chunk_steps-1 of lo / hi: the ends of the steps (the start is e).
        lo.resize(chunk_steps, 2);
        hi.resize(chunk_steps, 2);
        runner[lane]->advance(piece, chunk_dt, chunk_steps, lo, hi);
      } else {
        runner[lane].reset();
        const LpvSystem system = lateral_system(speed, e, options);
        detail::ModelRun run = detail::run_model(system, options, invariant, chunk_dt, chunk_steps, &cache->prediction);
        lo = run.lower.bottomRows(chunk_steps);
        hi = run.upper.bottomRows(chunk_steps);
      }
      for (Eigen::Index j = 1; j <= chunk_steps; ++j) {
        const double at = integer_chunk ? a + static_cast<double>(j) : z;
        if (at == std::floor(at)) {
          record(static_cast<std::size_t>(at), lane, {lo(j - 1, 0), hi(j - 1, 0)}, {lo(j - 1, 1), hi(j - 1, 1)});
        }
      }
      e.lower = lo.row(chunk_steps - 1).transpose();
      e.upper = hi.row(chunk_steps - 1).transpose();
    }
  }
  return out;
}

}  // namespace lpvbox::highway
