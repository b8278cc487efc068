#include <lpvbox/io/transform_writer.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace lpvbox::io {
namespace {

nlohmann::json matrix(const Eigen::MatrixXd& M) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace

std::string transform_to_json(const MetzlerTransform& transform,
                              const std::vector<TransformMethod>& intersected_with) {
  nlohmann::json j;
  j["method"] = std::string(to_string(transform.method));
  j["metzler"] = transform.is_metzler();
  j["S"] = matrix(transform.S);
  j["S_inverse"] = matrix(transform.S_inverse);
  j["A0"] = matrix(transform.transformed_A0);
  j["condition_number"] = transform.condition_number;
  j["metzler_part"] = matrix(transform.metzler_part);
  j["remainder"] = matrix(transform.remainder);
  j["symmetric_mode_abscissa"] = transform.symmetric_mode_abscissa;
  j["stable"] = transform.symmetric_mode_abscissa < 0.0;
  j["rationale"] = transform.rationale;
  j["time_varying"] = transform.is_time_varying();
  if (transform.is_time_varying()) {
    // What varies (spec/cli.md): w = R(t)^T S^-1 (x - x_c), R(t) the rotation of each pair.
    j["frequencies"] = transform.frame.frequencies();
    nlohmann::json blocks = nlohmann::json::array();
    for (const RotatingBlock& b : transform.frame.blocks()) {
      blocks.push_back({{"first", b.first}, {"size", b.size}, {"real_part", b.real_part},
                        {"frequency", b.frequency}});
    }
    j["blocks"] = std::move(blocks);
    j["abscissa"] = transform.frame.abscissa();
    j["rotation"] = "w = R(t)^T S^-1 (x - x_c); R(t) turns each pair's coordinates by frequency * t";
  }
  if (!intersected_with.empty()) {
    nlohmann::json bases = nlohmann::json::array();
    for (const TransformMethod m : intersected_with) bases.push_back(std::string(to_string(m)));
    j["intersected_with"] = std::move(bases);
  }
  return j.dump(2) + "\n";
}

}  // namespace lpvbox::io
