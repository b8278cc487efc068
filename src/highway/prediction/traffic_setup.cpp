#include "traffic_setup.hpp"

#include <lpvbox/errors.hpp>

#include <lpvbox/interval/rounding.hpp>

#include "bicycle_remainder.hpp"
#include "predictions_on_cache.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

namespace lpvbox::highway::detail {
namespace {

bool contains(const std::vector<int>& lanes, int lane) {
  return std::find(lanes.begin(), lanes.end(), lane) != lanes.end();
}

}  // namespace

void order_front_to_back(const TrafficSnapshot& snapshot, TrafficSetup& setup) {
  const std::size_t n = snapshot.vehicles.size();
  LPVBOX_DEMAND(setup.lanes.size() == n);
  // Front to back: a vehicle's front vehicles are ahead, hence predicted before it.
  setup.order.resize(n);
  std::iota(setup.order.begin(), setup.order.end(), std::size_t{0});
  std::stable_sort(setup.order.begin(), setup.order.end(), [&](std::size_t a, std::size_t b) {
    return snapshot.vehicles[a].state.x > snapshot.vehicles[b].state.x;
  });
  setup.scans.clear();
  setup.scan_vehicles.clear();
  // Each lane's fronts: order[rank - 1], order[rank - 2], ... are the vehicles nearest first
  // (x does not decrease along them; those at x itself are not ahead).
  setup.scan_starts.reserve(n + 1);
  setup.scan_starts.assign(1, 0);
  std::size_t lanes_in_all = 0;
  for (const std::vector<int>& lanes : setup.lanes) lanes_in_all += lanes.size();
  setup.scans.reserve(lanes_in_all);
  setup.scan_vehicles.reserve(2 * lanes_in_all);
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = setup.order[rank];
    const double x = snapshot.vehicles[i].state.x;
    for (const int lane : setup.lanes[i]) {
      TrafficSetup::LaneScan scan{lane, setup.scan_vehicles.size(), 0, false};
      for (std::size_t r = rank; r-- > 0;) {
        const std::size_t j = setup.order[r];
        if (!(snapshot.vehicles[j].state.x > x) || !contains(setup.lanes[j], lane)) continue;
        setup.scan_vehicles.push_back(j);
        if (setup.lanes[j].size() == 1) {  // the last candidate of this lane
          scan.stopped = true;
          break;
        }
      }
      scan.end = setup.scan_vehicles.size();
      setup.scans.push_back(scan);
    }
    setup.scan_starts.push_back(setup.scans.size());
  }
}

TrafficSetup traffic_setup(const TrafficSnapshot& snapshot,
                           const HighwayPredictionOptions& options) {
  validate(options);
  if (snapshot.lanes < 1)
    throw InputError("lanes: expected >= 1, got " + std::to_string(snapshot.lanes));
  if (!(std::isfinite(snapshot.lane_width) && snapshot.lane_width > 0.0)) {
    throw InputError("lane_width: expected a number > 0, got " +
                     std::to_string(snapshot.lane_width));
  }
  TrafficSetup setup;
  setup.steps = step_count(options.horizon, options.dt);
  setup.decisions = decision_steps(snapshot.t0, static_cast<double>(setup.steps), options.dt,
                                   options.decision_period);
  if (snapshot.lanes_decided && !setup.decisions.empty() && setup.decisions.front() == 0.0) {
    setup.decisions.erase(setup.decisions.begin());  // taken before the snapshot
  }
  const int decision_count = static_cast<int>(setup.decisions.size());
  const std::size_t n = snapshot.vehicles.size();
  // Lanes each vehicle may target during the horizon.
  setup.lanes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ObservedVehicle& v = snapshot.vehicles[i];
    const VehicleState& e = v.observation_error;
    if (!(e.x >= 0.0 && e.y >= 0.0 && e.v >= 0.0 && e.heading >= 0.0)) {
      throw InputError("vehicles[" + std::to_string(i) +
                       "].observation_error: expected every entry >= 0");
    }
    setup.lanes[i] = reachable_lanes(v, options.lane_model, snapshot.lanes, decision_count);
  }
  order_front_to_back(snapshot, setup);
  return setup;
}

EgoFront ego_front(const TrafficSnapshot& snapshot, const EgoPlan& plan, Eigen::Index steps,
                   const HighwayPredictionOptions& options) {
  EgoFront ego;
  ego.x0 = plan.states.empty() ? 0.0 : plan.states.front().x;
  ego.track = ego_track(plan, steps, options.dt, options.ego_max_acceleration);
  ego.lanes.reserve(2 * static_cast<std::size_t>(steps + 1));
  for (Eigen::Index k = 0; k <= steps; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    ego.lanes.push_back(lane_of(plan.states[ku].y, snapshot.lane_width, snapshot.lanes));
    if (ku < plan.target_lanes.size()) ego.lanes.push_back(plan.target_lanes[ku]);
  }
  std::sort(ego.lanes.begin(), ego.lanes.end());
  ego.lanes.erase(std::unique(ego.lanes.begin(), ego.lanes.end()), ego.lanes.end());
  // Per step [t_k, t_k+1]: the target lanes of the step and every lane the ego's y crosses
  // between the two samples (y moves by far less than a lane within a step, so the lanes
  // between the two samples' lanes are all it can be in).
  const auto step_count = static_cast<std::size_t>(steps);
  ego.step_lane_starts.reserve(step_count + 1);
  ego.step_lane_values.reserve(4 * step_count);
  ego.step_lane_starts.push_back(0);
  for (std::size_t k = 0; k < step_count; ++k) {
    const int a = lane_of(plan.states[k].y, snapshot.lane_width, snapshot.lanes);
    const int b = lane_of(plan.states[k + 1].y, snapshot.lane_width, snapshot.lanes);
    for (int lane = std::min(a, b); lane <= std::max(a, b); ++lane)
      ego.step_lane_values.push_back(lane);
    // The target may change within the step (a decision instant off the grid): both samples'.
    for (std::size_t j = k; j <= k + 1 && j < plan.target_lanes.size(); ++j) {
      ego.step_lane_values.push_back(plan.target_lanes[j]);
    }
    ego.step_lane_starts.push_back(ego.step_lane_values.size());
  }
  return ego;
}

std::vector<std::size_t> candidate_fronts(const TrafficSnapshot& snapshot,
                                          const TrafficSetup& setup, std::size_t rank,
                                          const EgoFront* ego) {
  const std::size_t n = snapshot.vehicles.size();
  const double x = snapshot.vehicles[setup.order[rank]].state.x;
  // Per lane it may follow: every vehicle ahead that may be in that lane, up to and including
  // the first one that surely stays in it (no vehicle behind that one can be the front); the ego
  // (index n), when ahead, comes before the first of them beyond it, and ends the lane when it
  // surely stays in it.
  const bool ego_ahead = ego != nullptr && ego->x0 > x;
  std::vector<std::size_t> fronts;
  // A vehicle met in several lanes is listed once, where first met (within one lane each is
  // met once: one lane needs no test).
  const bool several_lanes = setup.scan_starts[rank + 1] - setup.scan_starts[rank] > 1;
  std::vector<char> added(several_lanes ? n + 1 : 0, 0);
  const auto add = [&](std::size_t index) {
    if (several_lanes) {
      if (added[index]) return;
      added[index] = 1;
    }
    fronts.push_back(index);
  };
  for (std::size_t s = setup.scan_starts[rank]; s < setup.scan_starts[rank + 1]; ++s) {
    const TrafficSetup::LaneScan& scan = setup.scans[s];
    const bool ego_in_lane = ego_ahead && contains(ego->lanes, scan.lane);
    const bool ego_ends = ego_in_lane && ego->lanes.size() == 1;
    bool ego_pending = ego_ahead, ended = false;
    for (std::size_t k = scan.begin; k < scan.end; ++k) {
      const std::size_t j = setup.scan_vehicles[k];
      if (ego_pending && ego->x0 < snapshot.vehicles[j].state.x) {
        ego_pending = false;
        if (ego_in_lane) add(n);
        if (ego_ends) {
          ended = true;
          break;
        }
      }
      add(j);
    }
    // Beyond the lane's last candidate: the ego, unless one of them surely stays in the lane.
    if (!ended && ego_pending && !scan.stopped && ego_in_lane) add(n);
  }
  return fronts;
}

LongitudinalTrack predict_track(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                std::size_t vehicle_index,
                                std::vector<const LongitudinalTrack*> fronts,
                                const HighwayPredictionOptions& options, HighwayCache& cache,
                                std::vector<std::vector<char>> present,
                                const std::vector<double>& lag_rate) {
  const ObservedVehicle& vehicle = snapshot.vehicles[vehicle_index];
  LPVBOX_DEMAND(present.empty() || present.size() == fronts.size());
  // Nearest first (by the lower bound at t0), each front with its presence mask.
  std::vector<std::size_t> by_x(fronts.size());
  std::iota(by_x.begin(), by_x.end(), std::size_t{0});
  std::stable_sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) {
    return fronts[a]->x.front()[0] < fronts[b]->x.front()[0];
  });
  std::vector<const LongitudinalTrack*> sorted(fronts.size());
  std::vector<std::vector<char>> sorted_present(present.empty() ? 0 : fronts.size());
  for (std::size_t r = 0; r < by_x.size(); ++r) {
    sorted[r] = fronts[by_x[r]];
    if (!present.empty()) sorted_present[r] = std::move(present[by_x[r]]);
  }
  return predict_longitudinal_on(vehicle, sorted, setup.steps, options, &cache, sorted_present,
                                 lag_rate);
}

VehicleBoxes vehicle_boxes(const TrafficSetup& setup, const LongitudinalTrack& track,
                           const LateralTrack& lateral,
                           const std::vector<std::vector<Bounds>>* mode_x) {
  const auto rows = [&](const std::vector<Bounds>& y, const std::vector<Bounds>& heading,
                        const std::vector<Bounds>* x = nullptr) {
    std::vector<StateBox> boxes(static_cast<std::size_t>(setup.steps + 1));
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      boxes[k].x = x != nullptr ? (*x)[k] : track.x[k];  // the track is common to the modes
      boxes[k].v = track.v[k];
      boxes[k].y = y[k];
      boxes[k].heading = heading[k];
    }
    return boxes;
  };
  VehicleBoxes out;
  out.boxes = rows(lateral.y, lateral.heading);
  if (lateral.modes.size() > 1) {
    std::vector<PredictedMode> modes;
    modes.reserve(lateral.modes.size());
    for (std::size_t m = 0; m < lateral.modes.size(); ++m) {
      const LateralMode& mode = lateral.modes[m];
      modes.push_back(
          {mode.lanes, rows(mode.y, mode.heading, mode_x != nullptr ? &(*mode_x)[m] : nullptr)});
    }
    out.modes = std::make_shared<const std::vector<PredictedMode>>(std::move(modes));
  }
  return out;
}

namespace {

/// Whether every entry of `need` is within `have`.
bool within(const std::vector<double>& need, const std::vector<double>& have) {
  for (std::size_t k = 0; k < need.size(); ++k)
    if (!(need[k] <= (k < have.size() ? have[k] : 0.0))) return false;
  return true;
}

}  // namespace

BicycleLateral bicycle_lateral(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                               std::size_t vehicle_index, const LongitudinalTrack& track,
                               const HighwayPredictionOptions& options, HighwayCache& cache) {
  const ObservedVehicle& vehicle = snapshot.vehicles[vehicle_index];
  // Soundness, per mode, by induction over the steps (docs/soundness.md §8): if the truth
  // following a mode's lanes is in its box at t_k, the Picard tube of step k holds it over the
  // step (the tube bounds the truth's own dynamics), so its remainders on the step are within
  // the ones the tube gives; when those are within the run's input box and parameter box for
  // every step of the mode, the truth is on [t0, t_k+1] a trajectory of the LPV form with
  // admissible inputs, which the prediction encloses at t_k+1 (causality). A mode whose
  // remainders are not covered takes the kinematic bound instead.
  // The first guess is the ladder's rung for a vehicle near its lane centre (its gain 2^-9 also
  // covers, over a step's tested box, a vehicle a little off the centre, so that the sweep keeps
  // that box's needs without a second enclosure); each retry widens
  // the run to the rungs above what the uncovered modes asked for, as long as these are ones
  // the LPV form can carry.
  const auto carried = [](const LateralRemainder& n) {
    return n.sinc_deficit <= 0.25 && n.gain_excess <= 0.5 && n.gain_deficit <= 0.5 &&
           n.cut_deficit <= 0.5;
  };
  const auto size_of = [](const LateralRemainder& n) {
    return n.sinc_deficit + n.gain_excess + n.gain_deficit + n.cut_deficit;
  };
  LateralRemainder guess{.y_rate = 0x1p-6, .sinc_deficit = 0x1p-7, .gain_excess = 0x1p-9};
  BicycleLateral out;
  // The run that covers the most modes so far (a later one on a tie).
  struct Run {
    LateralTrack lateral;
    RemainderBounds need;
    std::vector<char> covered;
    std::ptrdiff_t count = -1;
  } best;
  constexpr int kAttempts = 4;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    Run run;
    run.lateral = predict_lateral_on(vehicle, track, snapshot.lanes, snapshot.lane_width,
                                     setup.decisions, options, &cache, guess);
    run.need = bicycle_remainders(run.lateral, track, vehicle, snapshot.lane_width, setup.decisions,
                                  options, guess);
    run.covered.assign(run.need.mode_need.size(), 0);
    // The uncovered modes the LPV form can carry, smallest needs first: the next run covers the
    // ones within twice the smallest (covering a slow lane change in the same run would widen
    // the boxes of every mode).
    double smallest = INFINITY;
    for (std::size_t m = 0; m < run.covered.size(); ++m) {
      run.covered[m] = guess.covers(run.need.mode_need[m]) ? 1 : 0;
      if (run.covered[m] == 0 && carried(run.need.mode_need[m]))
        smallest = std::min(smallest, size_of(run.need.mode_need[m]));
    }
    run.count = std::count(run.covered.begin(), run.covered.end(), 1);
    const bool all = run.count == static_cast<std::ptrdiff_t>(run.covered.size());
    const bool better = run.count >= best.count;
    LateralRemainder target = guess;
    if (!all && smallest < INFINITY) {
      for (std::size_t m = 0; m < run.covered.size(); ++m) {
        const LateralRemainder& n = run.need.mode_need[m];
        if (run.covered[m] == 0 && carried(n) && size_of(n) <= 2.0 * smallest)
          target = target.max(n);
      }
    }
    if (better) best = std::move(run);
    if (all || !better || smallest == INFINITY) break;
    const auto next = [](double have, double want) {
      return want > have ? ladder_up(want * 1.25) : have;
    };
    // The rate form's additive sin bound beyond a quarter of a metre per second: the form off.
    guess = {.y_rate = target.y_rate > 0.25 ? INFINITY : next(guess.y_rate, target.y_rate),
             .sinc_deficit = next(guess.sinc_deficit, target.sinc_deficit),
             .gain_excess = next(guess.gain_excess, target.gain_excess),
             .gain_deficit = next(guess.gain_deficit, target.gain_deficit),
             .cut_deficit = next(guess.cut_deficit, target.cut_deficit)};
  }
  out.lateral = std::move(best.lateral);
  out.mode_lag_rate = std::move(best.need.mode_lag_rate);
  const std::size_t steps = static_cast<std::size_t>(setup.steps);
  if (best.count < static_cast<std::ptrdiff_t>(best.covered.size())) {
    // The uncovered modes: the nonlinear dynamics' own interval sweep, else the kinematic bound.
    std::optional<KinematicRows> kinematic;
    for (std::size_t m = 0; m < best.covered.size(); ++m) {
      if (best.covered[m] != 0) continue;
      LateralMode& mode = out.lateral.modes[m];
      std::optional<KinematicRows> rows = nonlinear_sweep(
          mode.lanes, track, vehicle, snapshot.lane_width, setup.decisions, options);
      if (!rows) {
        if (!kinematic) kinematic = kinematic_rows(track, vehicle, options);
        rows = *kinematic;
      }
      mode.y = std::move(rows->y);
      mode.heading = std::move(rows->heading);
      out.mode_lag_rate[m] = std::move(rows->lag_rate);
    }
    hull_of_modes(out.lateral);
  }
  out.lag_rate.assign(steps, 0.0);
  for (const std::vector<double>& lag : out.mode_lag_rate)
    for (std::size_t k = 0; k < steps; ++k) out.lag_rate[k] = std::max(out.lag_rate[k], lag[k]);
  return out;
}

LongitudinalTrack vehicle_track(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                std::size_t vehicle_index,
                                const std::vector<const LongitudinalTrack*>& fronts,
                                const EgoFront* overtaking_ego,
                                const HighwayPredictionOptions& options, HighwayCache& cache,
                                const std::vector<double>& lag_rate,
                                const LongitudinalTrack* without_ego) {
  LPVBOX_DEMAND(without_ego == nullptr || lag_rate.empty());
  LongitudinalTrack track =
      without_ego != nullptr
          ? *without_ego
          : predict_track(snapshot, setup, vehicle_index, fronts, options, cache, {}, lag_rate);
  if (overtaking_ego != nullptr) {
    overtaking_fixed_point(snapshot, setup, vehicle_index, fronts, *overtaking_ego, options, cache,
                           track, lag_rate);
  }
  return track;
}

VehicleBoxes lpv_boxes(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                       std::size_t vehicle_index, const LongitudinalTrack& track,
                       const HighwayPredictionOptions& options, HighwayCache& cache) {
  return vehicle_boxes(setup, track,
                       predict_lateral_on(snapshot.vehicles[vehicle_index], track, snapshot.lanes,
                                          snapshot.lane_width, setup.decisions, options, &cache));
}

VehicleBoxes bicycle_vehicle(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                             std::size_t vehicle_index,
                             const std::vector<const LongitudinalTrack*>& fronts,
                             const EgoFront* overtaking_ego, LongitudinalTrack& track,
                             const HighwayPredictionOptions& options, HighwayCache& cache) {
  // The fixed point on the lag: a track computed with lag L and a lateral prediction made with
  // its speeds whose tubes need a lag within L are consistent (the same induction over the steps
  // as bicycle_lateral: the speed on a step is bounded a priori from its start, so the tubes
  // need nothing of the step's own longitudinal bounds).
  if (!options.bicycle_remainders) return lpv_boxes(snapshot, setup, vehicle_index, track, options, cache);
  const auto with_lag = [&](const std::vector<double>& lag) {
    return vehicle_track(snapshot, setup, vehicle_index, fronts, overtaking_ego, options, cache, lag);
  };
  BicycleLateral lateral = bicycle_lateral(snapshot, setup, vehicle_index, track, options, cache);
  if (!track.position_feedback) {
    // The lag does not enter the speed, so the lateral prediction stands, unless the lower x
    // bound lets an overtaking ego ahead of the vehicle on some step: then the track is made
    // again below, with the lag as an input (so lagging it in place here loses nothing).
    // Each mode lags by its own headings' bound (the speed is the same for all), from the x
    // before the lag.
    std::vector<std::vector<Bounds>> mode_x;
    if (lateral.lateral.modes.size() > 1) {
      mode_x.reserve(lateral.mode_lag_rate.size());
      for (const std::vector<double>& lag : lateral.mode_lag_rate) {
        LongitudinalTrack own;
        own.x = track.x;
        own.x_tube = track.x_tube;
        apply_lag(own, lag, options.dt);
        mode_x.push_back(std::move(own.x));
      }
    }
    apply_lag(track, lateral.lag_rate, options.dt);
    const bool ego_ahead = overtaking_ego != nullptr && [&] {
      std::vector<char> present(static_cast<std::size_t>(setup.steps), 0);
      return grow_ego_presence(*overtaking_ego, setup.lanes[vehicle_index], track, present);
    }();
    if (!ego_ahead)
      return vehicle_boxes(setup, track, lateral.lateral, mode_x.empty() ? nullptr : &mode_x);
  }
  std::vector<double> lag(static_cast<std::size_t>(setup.steps), 0.0);
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < lag.size(); ++k)
      lag[k] = ladder_up(std::max(lag[k], lateral.lag_rate[k]) * 1.0625);
    track = with_lag(lag);
    lateral = bicycle_lateral(snapshot, setup, vehicle_index, track, options, cache);
    if (within(lateral.lag_rate, lag)) return vehicle_boxes(setup, track, lateral.lateral);
  }
  // No fixed point: the a-priori lag v_max (1 - cos psi_max), |psi| <= max(|psi(0)|, pi/2), with
  // v_max the track's a-priori top speed (max(v(0), v0): the controller never exceeds it).
  const ObservedVehicle& vehicle = snapshot.vehicles[vehicle_index];
  const double heading = std::abs(vehicle.state.heading) + vehicle.observation_error.heading;
  const double v_max =
      std::max(vehicle.state.v + vehicle.observation_error.v, vehicle.desired_speed);
  const double worst = heading <= std::numbers::pi / 2.0 ? 1.0 : 2.0;
  std::fill(lag.begin(), lag.end(), rounding::up(v_max * worst * (1.0 + 1e-12)));
  track = with_lag(lag);
  lateral = bicycle_lateral(snapshot, setup, vehicle_index, track, options, cache);
  return vehicle_boxes(setup, track, lateral.lateral);
}

bool ego_may_overtake(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                      std::size_t vehicle_index, const EgoFront& ego) {
  if (ego.x0 > snapshot.vehicles[vehicle_index].state.x)
    return false;  // ahead: a candidate already
  const std::vector<int>& lanes = setup.lanes[vehicle_index];
  return std::any_of(ego.lanes.begin(), ego.lanes.end(),
                     [&](int lane) { return contains(lanes, lane); });
}

bool grow_ego_presence(const EgoFront& ego, const std::vector<int>& lanes,
                       const LongitudinalTrack& track, std::vector<char>& present) {
  bool grew = false;
  for (std::size_t k = 0; k < present.size(); ++k) {
    if (present[k] == 0 && ego.track.x_tube[k][1] >= track.x_tube[k][0] && [&] {
          const std::span<const int> step = ego.step_lanes(k);
          return std::any_of(step.begin(), step.end(),
                             [&](int lane) { return contains(lanes, lane); });
        }()) {
      present[k] = 1;
      grew = true;
    }
  }
  return grew;
}

void overtaking_fixed_point(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                            std::size_t vehicle_index,
                            const std::vector<const LongitudinalTrack*>& fronts,
                            const EgoFront& ego, const HighwayPredictionOptions& options,
                            HighwayCache& cache, LongitudinalTrack& track,
                            const std::vector<double>& lag_rate) {
  // Fixed point (docs/highway.md, "What is guaranteed"): M = the steps where the ego's x tube
  // reaches the vehicle's lower bound; predict with the ego as a candidate on M only; repeat
  // until M stops growing (at most K times: M only grows). At the end every step outside M has
  // ego_x_tube upper < the vehicle's x_tube lower, for the prediction made with M.
  // Soundness, by induction over time: if the truth is in the boxes up to t_k and k is not in
  // M, let tau be the last time of [t_k, t_k+1] up to which the ego has not been the front.
  // Until tau the truth's input is inside the model's bounds, and the prediction encloses every
  // trajectory with such inputs up to tau (causality: extend the input admissibly after tau), so
  // x_i(tau) >= x_tube lower > ego upper >= x_ego(tau); by continuity the ego stays behind a
  // while after tau, so tau = t_k+1: the ego is not the front on step k, whose bounds then hold.
  // On the steps of M the ego is a candidate and its terms are in the bounds.
  std::vector<char> present(static_cast<std::size_t>(setup.steps), 0);
  if (!grow_ego_presence(ego, setup.lanes[vehicle_index], track, present)) return;
  std::vector<const LongitudinalTrack*> with_ego = fronts;
  with_ego.push_back(&ego.track);
  do {
    std::vector<std::vector<char>> masks(with_ego.size());
    masks.back() = present;
    track = predict_track(snapshot, setup, vehicle_index, with_ego, options, cache,
                          std::move(masks), lag_rate);
  } while (grow_ego_presence(ego, setup.lanes[vehicle_index], track, present));
}

}  // namespace lpvbox::highway::detail
