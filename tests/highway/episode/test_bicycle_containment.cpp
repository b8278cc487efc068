// Containment of the nonlinear bicycle truth by the per-vehicle interval predictor (issue 5,
// part 6; docs/highway.md, "Containment of the nonlinear bicycle truth"). The predictor is
// guaranteed for the LPV form only; the bicycle truth is that form exactly while a vehicle is on
// its lane centre with heading 0 (x' = v cos 0 = v, y' = v sin 0 = 0, psi' = theta5 (asin(0) - 0)
// = 0), its applied acceleration is an admissible LPV value and the order along x does not
// change. These tests check that every such box contains the truth (the guarantee, against the
// nonlinear simulation), that the misses lie elsewhere and are explained by the linearisation
// around the lane centre or by an order change, and the containment rates measured by
// bench/measure_highway_containment (1000 seeds of D there; a few seeds here).

#include <gtest/gtest.h>

#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>

namespace lpvbox::highway {
namespace {

constexpr double kTolerance = 1e-9;  // check_containment's default

/// D with its seed, predictor and, if asked, MOBIL off: every vehicle listed with the theta,
/// lane and speeds build_traffic draws from the seed, so the same traffic without lane changes.
/// At 40 m gaps (D's default is 80 m): every driver starts inside its desired gap and brakes at
/// the clip, the hardest case for the predictor (the measured bounds below are from it).
Scenario dense_traffic(std::uint64_t seed, Method predictor, bool lane_changes) {
  Scenario scenario = scenario_dense_traffic();
  scenario.traffic->spacing = 40.0;
  scenario.seed = seed;
  scenario.predictor = predictor;
  if (lane_changes) return scenario;
  Scenario fixed = scenario;
  fixed.vehicles.clear();
  fixed.traffic.reset();
  for (const TrafficVehicle& vehicle : build_traffic(scenario)) {
    if (vehicle.role == VehicleRole::ego) continue;
    fixed.vehicles.push_back(VehicleSpec{vehicle.lane, vehicle.initial.x, vehicle.initial.v,
                                         vehicle.desired_speed, vehicle.theta, false});
  }
  return fixed;
}

/// The episode with the scenario's own prediction callback.
Episode run(const Scenario& scenario) {
  return simulate(scenario, make_prediction_callback(scenario));
}

/// The episode with the predictor's disturbance bounds |omega_x|, |omega_y| set to 0 (the truth
/// has no disturbance: the LPV truth is still contained, the bicycle's residuals no longer).
Episode run_without_disturbance_bounds(const Scenario& scenario) {
  HighwayPredictionOptions options = prediction_options(scenario);
  options.omega_x = 0.0;
  options.omega_y = 0.0;
  return simulate(scenario, [options](const TrafficSnapshot& snapshot) {
    return predict_traffic(snapshot, options);
  });
}

/// Whether the applied (clipped) acceleration of vehicle i at step r is theta1' (v0 - v) +
/// eta2' m2 + eta3' m3 for some theta1' in [0.15, 0.45], eta2' in [0, 0.45], eta3' in [0, 3]
/// (the predictor's time-varying parameters; m2, m3 <= 0 the min terms): the values form the
/// interval [0.15 d + 0.45 m2 + 3 m3, 0.45 d] for d = v0 - v >= 0 (ends swapped in d for d < 0).
bool acceleration_admissible(const Episode& e, std::size_t i, std::size_t r,
                             const VehicleState* front) {
  const VehicleState& z = e.states[r][i];
  const DriverParameters& theta = *e.vehicles[i].theta;
  const double v0 = e.vehicles[i].desired_speed;
  const double command = linear_acceleration(theta, v0, z, front);
  const double applied = saturate(Control{command, 0.0}, z.v).acceleration;
  const ThetaBox box;
  const double d = v0 - z.v;
  double low = std::min(box.theta1[0] * d, box.theta1[1] * d);
  const double high = std::max(box.theta1[0] * d, box.theta1[1] * d);
  if (front != nullptr) {
    low += box.theta2[1] * std::min(front->v - z.v, 0.0) +
           box.theta3[1] * std::min(front->x - z.x - (kJamDistance + z.v * kTimeGap), 0.0);
  }
  return low <= applied && applied <= high;
}

/// What the truth of one vehicle did from t0 up to the time of a box.
struct Window {
  /// y = y_L and psi = 0 exactly at every step (the bicycle truth is then the LPV form's).
  bool on_lane_centre = true;
  /// The simulation's front vehicle at every step was ahead of the vehicle at t0.
  bool order_kept = true;
  bool acceleration_admissible = true;
  /// Integral of v (1 - cos psi) (trapezoids on the steps): how far x' = v cos psi lags x' = v.
  double cos_lag = 0.0;

  [[nodiscard]] bool inside_lpv_form() const {
    return on_lane_centre && order_kept && acceleration_admissible;
  }
};

/// One box against the truth.
struct BoxCheck {
  int id = 0;
  double t0 = 0.0;
  std::array<double, 4> excess{};  ///< x, y, v, heading: > 0 outside
  bool behind = false;             ///< the truth's x below the box
  Window window;

  [[nodiscard]] bool outside() const {
    return std::any_of(excess.begin(), excess.end(), [](double x) { return x > kTolerance; });
  }
};

/// Calls `visit` for every box of every prediction whose time the episode reaches.
void for_each_box(const Episode& e, const std::function<void(const BoxCheck&)>& visit) {
  std::unordered_map<int, std::size_t> index_of;
  for (std::size_t i = 0; i < e.vehicles.size(); ++i) index_of[e.vehicles[i].id] = i;
  for (std::size_t p = 0; p < e.predictions.size(); ++p) {
    const TrafficPrediction& prediction = e.predictions[p];
    const auto s0 = static_cast<std::size_t>(e.decision_indices[p]);
    for (std::size_t v = 0; v < prediction.ids.size(); ++v) {
      const std::size_t i = index_of.at(prediction.ids[v]);
      BoxCheck check;
      check.id = prediction.ids[v];
      check.t0 = prediction.t0;
      double previous_lag_rate = 0.0;
      for (std::size_t k = 0; k < prediction.boxes[v].size() && s0 + k < e.states.size(); ++k) {
        const std::size_t r = s0 + k;
        const VehicleState& z = e.states[r][i];
        const int lane = e.target_lanes[r][i];
        Window& w = check.window;
        if (z.y != Road::lane_center(lane) || z.heading != 0.0) w.on_lane_centre = false;
        const VehicleState* front_state = nullptr;
        if (r + 1 < e.states.size()) {  // the front vehicle of the step [t_r, t_{r+1})
          const auto front = front_vehicle(e.states[r], e.target_lanes[r], i, lane);
          if (front) {
            front_state = &e.states[r][*front];
            if (!(e.states[s0][*front].x > e.states[s0][i].x)) w.order_kept = false;
          }
        }
        if (!acceleration_admissible(e, i, r, front_state)) w.acceleration_admissible = false;
        const double lag_rate = z.v * (1.0 - std::cos(z.heading));
        if (k > 0) w.cos_lag += 0.5 * (previous_lag_rate + lag_rate) * e.dt;
        previous_lag_rate = lag_rate;

        const StateBox& box = prediction.boxes[v][k];
        const std::array<double, 4> value{z.x, z.y, z.v, z.heading};
        const std::array<const std::array<double, 2>*, 4> bounds{&box.x, &box.y, &box.v,
                                                                 &box.heading};
        for (std::size_t c = 0; c < 4; ++c)
          check.excess[c] = std::max((*bounds[c])[0] - value[c], value[c] - (*bounds[c])[1]);
        check.behind = z.x < box.x[0];
        visit(check);
      }
    }
  }
}

/// Counts over the boxes of some episodes.
struct Counts {
  long long boxes = 0, outside = 0, inside_form = 0;
  [[nodiscard]] double rate() const {
    return 1.0 - static_cast<double>(outside) / static_cast<double>(boxes);
  }
};

/// Checks the guarantee on every box whose window is inside the LPV form, and counts.
Counts check_episode(const Episode& e, const std::string& label,
                     const std::function<void(const BoxCheck&)>& on_miss = {}) {
  Counts counts;
  for_each_box(e, [&](const BoxCheck& box) {
    ++counts.boxes;
    if (box.window.inside_lpv_form()) ++counts.inside_form;
    if (!box.outside()) return;
    ++counts.outside;
    EXPECT_FALSE(box.window.inside_lpv_form())
        << label << ": vehicle " << box.id << ", t0 = " << box.t0
        << ": a box whose window is inside the LPV form misses the truth";
    if (on_miss) on_miss(box);
  });
  // The same counts as the library's check.
  const ContainmentReport report = check_containment(e, kTolerance);
  EXPECT_EQ(report.checked, counts.boxes) << label;
  EXPECT_EQ(report.outside, counts.outside) << label;
  return counts;
}

TEST(BicycleContainment, ScenarioAHasNoMissForEverySeed) {
  // The target of A has no vehicle ahead (the ego is behind it, in another lane), starts on its
  // lane centre with heading 0 at v = v0: a = theta1 (v0 - v) = 0 and psi' = theta5 (asin(0) -
  // 0) = 0, so the bicycle truth is the straight line x = 100 + 23 t, y = 8, exactly the LPV
  // form's, whatever theta the seed draws. Every box must then contain it.
  for (const Method predictor : {Method::novel, Method::naive}) {
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      Scenario scenario = scenario_lone_target();
      scenario.seed = seed;
      scenario.predictor = predictor;
      const Episode episode = run(scenario);
      const std::string label =
          "A " + std::string(to_string(predictor)) + " seed " + std::to_string(seed);
      for (const auto& states : episode.states) {
        ASSERT_EQ(states[1].y, 8.0) << label;
        ASSERT_EQ(states[1].heading, 0.0) << label;
        ASSERT_EQ(states[1].v, 23.0) << label;
      }
      const Counts counts = check_episode(episode, label);
      EXPECT_EQ(counts.outside, 0) << label;
      EXPECT_EQ(counts.inside_form, counts.boxes) << label;
      EXPECT_EQ(counts.boxes, 19 * 31 + 16) << label;  // 20 predictions, the last ones cut at 20 s
    }
  }
}

TEST(BicycleContainment, DenseTrafficMissesOnlyOffTheLpvFormAndRarely) {
  // D with the defaults (|omega_x| <= 1 m/s, |omega_y| <= 0.5 m/s) and MOBIL on. Measured by
  // bench/measure_highway_containment over seeds 0-999 (docs/highway.md): 0 of 6 050 000 boxes
  // outside, for novel and naive; 0.20 % of the boxes have a window off the LPV form (a lane
  // change far from the lane centre, an order change, saturated steering or acceleration), so
  // even if all of those missed the rate would be 99.8 %. Bound: 99.5 %, with margin on that.
  // Every miss must lie off the form (check_episode: the guarantee).
  Counts total;
  long long lane_change_boxes = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const Episode episode = run(dense_traffic(seed, Method::novel, true));
    const Counts counts = check_episode(episode, "D seed " + std::to_string(seed));
    total.boxes += counts.boxes;
    total.outside += counts.outside;
    total.inside_form += counts.inside_form;
    for_each_box(episode, [&](const BoxCheck& box) {
      if (!box.window.on_lane_centre) ++lane_change_boxes;
    });
  }
  EXPECT_EQ(total.boxes, 8 * 10 * (19 * 31 + 16));
  EXPECT_GE(total.rate(), 0.995);
  // The seeds do exercise the nonlinearity: vehicles change lanes (seeds 0-7 make 12 target-lane
  // changes).
  EXPECT_GT(lane_change_boxes, 0);
  EXPECT_LT(total.inside_form, total.boxes);
}

TEST(BicycleContainment, WithoutDisturbanceBoundsTheCosLagExplainsEveryMiss) {
  // With omega_x = omega_y = 0 in the predictor (the truth has no disturbance, so the LPV truth
  // is still contained), nothing covers the bicycle's x' = v cos psi < v after a lane change:
  // for a vehicle whose speed box is exact (no vehicle ahead that may brake it), the lower x
  // bound is x0 + v t and the truth lags it by at most the integral of v (1 - cos psi). Measured
  // over seeds 0-999 (bench, --omega-x 0 --omega-y 0): 149 boxes outside, all in x, all behind,
  // excess / lag at most 0.999, none in y, v or heading; seeds 32-35 hold one case (seed 34,
  // vehicle 7, settling within 4 mm of its new lane's centre, |psi| < 6.4e-4 rad: 30 boxes,
  // 7.25e-7 m). The lag is a trapezoid sum on the steps, hence the 2 % margin.
  long long misses = 0;
  for (std::uint64_t seed = 32; seed < 36; ++seed) {
    const std::string label = "D omega 0 seed " + std::to_string(seed);
    const Episode episode =
        run_without_disturbance_bounds(dense_traffic(seed, Method::novel, true));
    check_episode(episode, label, [&](const BoxCheck& box) {
      ++misses;
      EXPECT_FALSE(box.window.on_lane_centre) << label;
      EXPECT_TRUE(box.behind) << label;
      EXPECT_LE(box.excess[0], 1.02 * box.window.cos_lag + kTolerance) << label;
      EXPECT_LE(box.excess[1], kTolerance) << label;
      EXPECT_LE(box.excess[2], kTolerance) << label;
      EXPECT_LE(box.excess[3], kTolerance) << label;
    });
  }
  EXPECT_GT(misses, 0) << "the experiment shows the cos lag (seed 34, vehicle 7)";
}

TEST(BicycleContainment, WithoutLaneChangesNothingMissesEvenWhenTheEgoOvertakes) {
  // MOBIL off, the same vehicles: they start on their lane centres with heading 0 and no lane
  // changes, so y = y_L and psi = 0 stay exact and the lateral linearisation is never used off
  // the centre. Then a miss needs an order change among the others (or an inadmissible
  // acceleration, which the scenarios never produce). Measured over seeds 0-999, lane changes
  // off: 0 boxes outside with the defaults; with omega = 0, 2 before the predictor took an ego
  // that gets ahead within the horizon as a front (seed 288, vehicle 6, which the ego - it brakes
  // for nobody - drives through and which then brakes behind it), and 0 since.
  long long order_misses = 0;
  for (std::uint64_t seed = 286; seed < 290; ++seed) {
    const Scenario scenario = dense_traffic(seed, Method::novel, false);
    for (const bool zero_omega : {false, true}) {
      const std::string label =
          "D lane changes off seed " + std::to_string(seed) + (zero_omega ? " omega 0" : "");
      const Episode episode = zero_omega ? run_without_disturbance_bounds(scenario) : run(scenario);
      for (const auto& states : episode.states) {
        for (std::size_t i = 1; i < states.size(); ++i) {
          ASSERT_EQ(states[i].y, Road::lane_center(episode.vehicles[i].lane)) << label;
          ASSERT_EQ(states[i].heading, 0.0) << label;
        }
      }
      const Counts counts = check_episode(episode, label, [&](const BoxCheck& box) {
        // check_episode already requires a window off the form; here it must be the order.
        EXPECT_FALSE(box.window.order_kept) << label;
      });
      if (zero_omega) {
        order_misses += counts.outside;
      } else {
        EXPECT_EQ(counts.outside, 0) << label;
      }
    }
  }
  EXPECT_EQ(order_misses, 0) << "seed 288, vehicle 6: the ego overtakes it, then it brakes behind";
}

/// The episode with the bicycle's remainders in the predictor (issue 20) and the disturbance
/// bounds scaled by `omega_scale` (1: the scenario's; 0: none, as the truth has none).
Episode run_with_remainders(const Scenario& scenario, double omega_scale) {
  HighwayPredictionOptions options = prediction_options(scenario);
  options.bicycle_remainders = true;
  options.omega_x *= omega_scale;
  options.omega_y *= omega_scale;
  return simulate(scenario, [options](const TrafficSnapshot& snapshot) {
    return predict_traffic(snapshot, options);
  });
}

TEST(BicycleContainment, WithTheRemaindersEveryBoxContainsTheBicycleTruth) {
  // The LPV form misses the nonlinear bicycle where a lane change leaves it (measured over
  // seeds 0-999 of D40 with MOBIL: 39 boxes outside, all but one in x, by up to 0.663 m: seed
  // 342, vehicle 6; seeds 36 and 42 hold 2 and 6 more). With the remainders every box contains
  // the truth, with the defaults and with no disturbance bound at all (where the LPV form's
  // misses are many, the previous test).
  long long lpv_misses = 0;
  for (const std::uint64_t seed : {36U, 42U, 342U}) {
    const Scenario scenario = dense_traffic(seed, Method::novel, true);
    lpv_misses += check_containment(run(scenario), kTolerance).outside;
    const std::string label = "D40 with remainders, seed " + std::to_string(seed);
    const ContainmentReport report =
        check_containment(run_with_remainders(scenario, 1.0), kTolerance);
    EXPECT_GT(report.checked, 0) << label;
    EXPECT_EQ(report.outside, 0) << label;
  }
  EXPECT_GT(lpv_misses, 0) << "the seeds must show the LPV form's misses";
  for (std::uint64_t seed = 32; seed < 36; ++seed) {
    const std::string label = "D40 omega 0 with remainders, seed " + std::to_string(seed);
    const ContainmentReport report = check_containment(
        run_with_remainders(dense_traffic(seed, Method::novel, true), 0.0), kTolerance);
    EXPECT_EQ(report.outside, 0) << label;
  }
}

TEST(BicycleContainment, WithTheRemaindersTheLoneTargetOfAKeepsItsWidths) {
  // Issue 20, "no inflation where the linearisation is good": A's target stays on its lane
  // centre; its lateral box with the remainders is at most 1.0 m wide over the horizon (the
  // LPV form's is 0.887 m at 2 s), and its x box grows beyond the LPV form's 2 omega_x t only
  // by the cos lag its own heading box allows: at most v (1 - cos psi_max) t, with psi_max the
  // box's largest heading and v = 23 m/s exact.
  Scenario a = *builtin_scenario("A");
  HighwayPredictionOptions lpv = prediction_options(a);
  HighwayPredictionOptions bicycle = lpv;
  bicycle.bicycle_remainders = true;
  TrafficSnapshot first;
  bool taken = false;
  (void)simulate(a, [&](const TrafficSnapshot& s) {
    if (!taken) first = s, taken = true;
    return predict_traffic(s, lpv);
  });
  ASSERT_TRUE(taken);
  const TrafficPrediction bicycle_prediction = predict_traffic(first, bicycle);
  const TrafficPrediction lpv_prediction = predict_traffic(first, lpv);
  const std::vector<StateBox>& with = bicycle_prediction.boxes[0];
  const std::vector<StateBox>& without = lpv_prediction.boxes[0];
  double psi_max = 0.0;
  for (std::size_t k = 0; k < with.size(); ++k) {
    const double t = static_cast<double>(k) * lpv.dt;
    psi_max = std::max({psi_max, std::abs(with[k].heading[0]), std::abs(with[k].heading[1])});
    EXPECT_LE(with[k].y[1] - with[k].y[0], 1.0) << "k " << k;
    EXPECT_LE(with[k].x[0], without[k].x[0]) << "k " << k;  // contains the LPV form's
    EXPECT_EQ(with[k].x[1], without[k].x[1]) << "k " << k;  // the lag only lowers x
    EXPECT_EQ(with[k].v[0], without[k].v[0]) << "k " << k;
    // Within a step the heading moves by at most dt |psi'| <= (1/15) theta5 (|target| + |psi|)
    // <= (5.07/15) (asin(2 * 0.5 / 23) + 0.051) < 0.04 rad beyond the rows (|y - y_L| < 0.5 m,
    // theta4 < 2, |psi| <= 0.051 on these rows): 0.05 rad covers it; the speed is 23 m/s plus
    // a_max dt.
    const double lag_bound =
        (23.0 + 6.0 / 15.0) * (1.0 - std::cos(std::min(psi_max + 0.05, 1.0))) * t;
    EXPECT_LE(without[k].x[0] - with[k].x[0], lag_bound + 1e-9) << "k " << k;
  }
  EXPECT_LT(psi_max, 0.2);
}
}  // namespace
}  // namespace lpvbox::highway
