#include <lpvbox/io/prediction_writer.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <string>

namespace lpvbox::io {
namespace {

nlohmann::json rows(const TimeSeries& series) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index k = 0; k < series.rows(); ++k) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index i = 0; i < series.cols(); ++i) row.push_back(series(k, i));
    out.push_back(std::move(row));
  }
  return out;
}

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round-trip
  out.append(buffer, result.ptr);
}

}  // namespace

std::string prediction_to_json(const Prediction& prediction) {
  nlohmann::json j;
  j["name"] = prediction.name;
  j["states"] = prediction.state_names;
  j["method"] = std::string(to_string(prediction.method));
  j["integrator"] = std::string(to_string(prediction.integrator));
  j["dt"] = prediction.dt;
  j["t"] = std::vector<double>(prediction.t.data(), prediction.t.data() + prediction.t.size());
  j["lower"] = rows(prediction.lower);
  j["upper"] = rows(prediction.upper);
  if (prediction.tube_lower && prediction.tube_upper) {
    j["tube"] = {{"lower", rows(*prediction.tube_lower)}, {"upper", rows(*prediction.tube_upper)}};
  }
  if (prediction.method == Method::novel) {
    j["aggregation"] = std::string(to_string(prediction.aggregation));
  }
  if (prediction.method == Method::subdivision) {
    // The subdivision hull is sound only when theta does not vary in time (spec/cli.md).
    j["assumption"] = "theta constant in time: the subdivision method is not valid for a "
                      "time-varying parameter";
  }
  if (prediction.transform) {
    j["transform"] = {{"method", std::string(to_string(prediction.transform->method))},
                      {"condition_number", prediction.transform->condition_number},
                      {"symmetric_mode_abscissa", prediction.transform->symmetric_mode_abscissa}};
    // What turns, for the time-varying coordinates (issue 18; static outputs unchanged).
    if (prediction.transform->is_time_varying())
      j["transform"]["frequencies"] = prediction.transform->frame.frequencies();
    // The further bases of PredictionOptions::coordinates intersect (issue 23).
    if (!prediction.intersected_with.empty()) {
      nlohmann::json bases = nlohmann::json::array();
      for (const TransformMethod m : prediction.intersected_with) bases.push_back(std::string(to_string(m)));
      j["transform"]["intersected_with"] = std::move(bases);
    }
    if (prediction.recentred) j["transform"]["recentred"] = true;  // also about the centroid
  }
  return j.dump() + "\n";
}

std::string prediction_to_csv(const Prediction& prediction) {
  std::string out = "t";
  for (const auto& name : prediction.state_names) out += "," + name + "_lower";
  for (const auto& name : prediction.state_names) out += "," + name + "_upper";
  out += "\n";
  for (Eigen::Index k = 0; k < prediction.t.size(); ++k) {
    append_number(out, prediction.t(k));
    for (Eigen::Index i = 0; i < prediction.lower.cols(); ++i) {
      out += ",";
      append_number(out, prediction.lower(k, i));
    }
    for (Eigen::Index i = 0; i < prediction.upper.cols(); ++i) {
      out += ",";
      append_number(out, prediction.upper(k, i));
    }
    out += "\n";
  }
  return out;
}

}  // namespace lpvbox::io
