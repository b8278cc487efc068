#include <lpvbox/highway/output/trajectories_writer.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace lpvbox::highway {

namespace {

// ordered_json keeps the spec's field order, which makes the file easier to read.
using Json = nlohmann::ordered_json;

constexpr std::array<MetaAction, 5> kMetaActions{MetaAction::lane_left, MetaAction::idle,
                                                 MetaAction::lane_right, MetaAction::faster,
                                                 MetaAction::slower};

Json interval(const std::array<double, 2>& bounds) { return Json::array({bounds[0], bounds[1]}); }

Json state_box(const StateBox& box) {
  Json row;
  row["x"] = interval(box.x);
  row["y"] = interval(box.y);
  row["v"] = interval(box.v);
  row["heading"] = interval(box.heading);
  return row;
}

Json state_row(const VehicleState& z) { return Json::array({z.x, z.y, z.v, z.heading}); }

template <typename T>
Json or_null(const std::optional<T>& value) {
  return value ? Json(*value) : Json(nullptr);
}

Json action_names(const std::vector<MetaAction>& sequence) {
  Json names = Json::array();
  for (const MetaAction action : sequence) names.push_back(std::string(to_string(action)));
  return names;
}

Json metrics_json(const EpisodeMetrics& metrics) {
  Json out;
  out["collisions"] = metrics.collisions;
  out["first_collision_time"] = or_null(metrics.first_collision_time);
  out["overtake_time"] = or_null(metrics.overtake_time);
  out["overtake_side"] = or_null(metrics.overtake_side);
  out["average_speed"] = metrics.average_speed;
  out["decisions"] = metrics.decisions;
  out["latency_median"] = or_null(metrics.latency_median);
  out["latency_max"] = or_null(metrics.latency_max);
  return out;
}

Json plan_json(const PlanDecision& decision, double episode_dt) {
  Json out;
  out["t0"] = decision.t0;
  out["action"] = std::string(to_string(decision.action));
  out["sequence"] = action_names(decision.sequence);
  out["value"] = decision.value;
  out["safe"] = decision.safe;
  Json values = Json::object();
  for (std::size_t a = 0; a < kMetaActions.size(); ++a) {
    values[std::string(to_string(kMetaActions[a]))] = decision.action_values[a];
  }
  out["action_values"] = std::move(values);
  // The step of a box is k in t0 + k dt of the planner's prediction (the episode's dt when the
  // decision carries no prediction).
  const double dt = decision.prediction.dt > 0.0 ? decision.prediction.dt : episode_dt;
  Json constraints = Json::array();
  for (const ConstrainingBox& constraint : decision.constraints) {
    Json item;
    item["sequence"] = action_names(constraint.sequence);
    item["id"] = constraint.vehicle_id;
    item["t"] = decision.t0 + static_cast<double>(constraint.step) * dt;
    item["box"] = state_box(constraint.box);
    constraints.push_back(std::move(item));
  }
  out["constraints"] = std::move(constraints);
  out["sequences"] = decision.sequences;
  out["distinct_plans"] = decision.distinct_plans;
  out["latency"] = decision.latency;
  Json plan = Json::array();
  for (const VehicleState& z : decision.plan.states) plan.push_back(state_row(z));
  out["plan"] = std::move(plan);
  return out;
}

}  // namespace

std::string trajectories_to_json(const Episode& episode, const EpisodeMetrics& metrics) {
  Json root;
  root["scenario"] = episode.scenario;
  root["dt"] = episode.dt;
  root["horizon"] = episode.horizon;
  root["predictor"] = std::string(lpvbox::to_string(episode.predictor));
  // simulate() makes one PlanDecision per decision with a planner and none without, and every
  // episode has a decision at t = 0.
  // A scripted episode's file has exactly the spec's keys; the planner's keys are additions.
  const bool planned = !episode.plans.empty();
  if (planned) root["planner"] = "robust";
  root["lanes"] = episode.lanes;
  if (planned) root["metrics"] = metrics_json(metrics);
  Json vehicles = Json::array();
  for (const TrafficVehicle& vehicle : episode.vehicles) {
    Json item;
    item["id"] = vehicle.id;
    item["role"] = std::string(to_string(vehicle.role));
    item["theta"] = vehicle.theta ? Json(*vehicle.theta) : Json(nullptr);
    vehicles.push_back(std::move(item));
  }
  root["vehicles"] = std::move(vehicles);

  Json truth;
  truth["t"] = episode.t;
  Json states = Json::object();
  for (std::size_t i = 0; i < episode.vehicles.size(); ++i) {
    Json rows = Json::array();
    for (const auto& step : episode.states) rows.push_back(state_row(step[i]));
    states[std::to_string(episode.vehicles[i].id)] = std::move(rows);
  }
  truth["states"] = std::move(states);
  root["truth"] = std::move(truth);

  Json predictions = Json::array();
  for (const TrafficPrediction& prediction : episode.predictions) {
    Json item;
    item["t0"] = prediction.t0;
    Json boxes = Json::object();
    for (std::size_t v = 0; v < prediction.ids.size(); ++v) {
      Json rows = Json::array();
      for (const StateBox& box : prediction.boxes[v]) rows.push_back(state_box(box));
      boxes[std::to_string(prediction.ids[v])] = std::move(rows);
    }
    item["boxes"] = std::move(boxes);
    // spec/highway.md: `modes` for the vehicles whose followed lane is uncertain, when any is.
    Json modes = Json::object();
    for (std::size_t v = 0; v < prediction.ids.size(); ++v) {
      if (modes_of(prediction, v).empty()) continue;
      Json list = Json::array();
      for (const PredictedMode& mode : modes_of(prediction, v)) {
        Json rows = Json::array();
        for (const StateBox& box : mode.boxes) rows.push_back(state_box(box));
        list.push_back(Json{{"lanes", mode.lanes}, {"boxes", std::move(rows)}});
      }
      modes[std::to_string(prediction.ids[v])] = std::move(list);
    }
    if (!modes.empty()) item["modes"] = std::move(modes);
    predictions.push_back(std::move(item));
  }
  root["predictions"] = std::move(predictions);

  if (planned) {
    Json plans = Json::array();
    for (const PlanDecision& decision : episode.plans) plans.push_back(plan_json(decision, episode.dt));
    root["plans"] = std::move(plans);
  }
  // nlohmann writes NaN and infinities as null.
  return root.dump() + "\n";
}

std::string trajectories_to_json(const Episode& episode) {
  return trajectories_to_json(episode, episode_metrics(episode));
}

void write_trajectories(const std::filesystem::path& directory, const Episode& episode,
                        const EpisodeMetrics& metrics) {
  io::write_file_atomically(directory / "trajectories.json", trajectories_to_json(episode, metrics));
}

void write_trajectories(const std::filesystem::path& directory, const Episode& episode) {
  write_trajectories(directory, episode, episode_metrics(episode));
}

}  // namespace lpvbox::highway
