#include <lpvbox/highway/trajectories_writer.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>

namespace lpvbox::highway {

namespace {

// ordered_json keeps the spec's field order, which makes the file easier to read.
using Json = nlohmann::ordered_json;

Json interval(const std::array<double, 2>& bounds) { return Json::array({bounds[0], bounds[1]}); }

}  // namespace

std::string trajectories_to_json(const Episode& episode) {
  Json root;
  root["scenario"] = episode.scenario;
  root["dt"] = episode.dt;
  root["horizon"] = episode.horizon;
  root["predictor"] = std::string(to_string(episode.predictor));
  root["lanes"] = episode.lanes;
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
    for (const auto& step : episode.states) {
      const VehicleState& z = step[i];
      rows.push_back(Json::array({z.x, z.y, z.v, z.heading}));
    }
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
      for (const StateBox& box : prediction.boxes[v]) {
        Json row;
        row["x"] = interval(box.x);
        row["y"] = interval(box.y);
        row["v"] = interval(box.v);
        row["heading"] = interval(box.heading);
        rows.push_back(std::move(row));
      }
      boxes[std::to_string(prediction.ids[v])] = std::move(rows);
    }
    item["boxes"] = std::move(boxes);
    predictions.push_back(std::move(item));
  }
  root["predictions"] = std::move(predictions);
  // nlohmann writes NaN and infinities as null.
  return root.dump() + "\n";
}

void write_trajectories(const std::filesystem::path& directory, const Episode& episode) {
  io::write_file_atomically(directory / "trajectories.json", trajectories_to_json(episode));
}

}  // namespace lpvbox::highway
