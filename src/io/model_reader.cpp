// Reader of lpvbox model files (spec/model-format.md, format "lpvbox/1").
//
// Every malformed model is reported as an InputError "SOURCE: PATH: expected ..., got ...", with
// PATH the JSON path of the offending field. The model classes validate again, but their messages
// cannot name the file or the field, so everything is checked here first.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <lpvbox/errors.hpp>
#include "json_messages.hpp"
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace lpvbox::io {

namespace {

using nlohmann::json;

constexpr std::string_view kFormat = "lpvbox/1";
// 2^p corners: beyond this the polytope is too large to enumerate (2^20 ~ one million).
constexpr std::size_t kMaxAffineParams = 20;
using namespace detail;  // JsonPath, quote, describe, ... (json_messages.hpp)

std::string shape(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

std::string count_of(std::size_t count, std::string_view noun) {
  return std::to_string(count) + " " + std::string(noun) + (count == 1 ? "" : "s");
}


/// Reads one model; holds the source name for messages and the dimensions found so far.
class Reader : public JsonReader {
 public:
  using JsonReader::JsonReader;

  LpvSystem system(const json& root);

 private:
  // Values.
  double number(const json& value, const JsonPath& path) const;
  double positive(const json& value, const JsonPath& path) const;
  Eigen::VectorXd vector(const json& value, const JsonPath& path, Eigen::Index size) const;
  Eigen::MatrixXd matrix(const json& value, const JsonPath& path) const;
  Eigen::MatrixXd square(const json& value, const JsonPath& path) const;
  Eigen::MatrixXd matrix_n(const json& value, const JsonPath& path) const;
  void check_ordered(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                     const JsonPath& lower_path) const;
  std::vector<std::string> names(const json& root, std::string_view key, std::string_view prefix,
                                 Eigen::Index count, std::string_view per) const;

  // Sections of the spec.
  void read_format(const json& root) const;
  UncertainDynamics read_dynamics(const json& root);
  UncertainDynamics read_polytope(const json& dynamics, const JsonPath& path);
  UncertainDynamics read_affine(const json& dynamics, const JsonPath& path);
  std::vector<AffineTerm> read_terms(const json& affine, const JsonPath& path) const;
  AffineTerm read_term(const json& term, const JsonPath& path) const;
  UncertainDynamics read_interval(const json& dynamics, const JsonPath& path);
  Eigen::MatrixXd read_B(const json& root) const;
  InputBounds read_input(const json& root) const;
  InputBounds read_constant_input(const json& input, const JsonPath& path) const;
  InputBounds read_varying_input(const json& input, const JsonPath& path) const;
  std::vector<double> read_times(const json& input, const JsonPath& path) const;
  std::vector<Eigen::VectorXd> read_samples(const json& input, const JsonPath& path,
                                            std::string_view key, std::size_t count) const;
  Box read_x0(const json& root) const;
  Eigen::VectorXd read_center(const json& root) const;

  /// Runs a model-class factory; its InputError (a case missed here) still names source and path.
  template <typename Factory>
  auto build(const JsonPath& path, Factory&& factory) const {
    try {
      return std::forward<Factory>(factory)();
    } catch (const InputError& error) {
      fail_message(path, error.what());
    }
  }

  Eigen::Index n_ = 0;  // state dimension, from the dynamics
  Eigen::Index m_ = 0;  // input dimension, from B
};

// ---------------------------------------------------------------------------------------------
// Failures




// ---------------------------------------------------------------------------------------------
// Values



double Reader::number(const json& value, const JsonPath& path) const {
  if (!value.is_number()) fail(path, "a number", describe(value));
  const double result = value.get<double>();
  // The parser already refuses overflow (1e400); this keeps the rule local and explicit.
  if (!std::isfinite(result)) fail(path, "a finite number", format_number(result));
  return result;
}

double Reader::positive(const json& value, const JsonPath& path) const {
  if (!value.is_number()) fail(path, "a number > 0", describe(value));
  const double result = number(value, path);
  if (!(result > 0.0)) fail(path, "a number > 0", format_number(result));
  return result;
}


Eigen::VectorXd Reader::vector(const json& value, const JsonPath& path, Eigen::Index size) const {
  const auto expected = "an array of " + count_of(static_cast<std::size_t>(size), "number");
  if (!value.is_array() || value.size() != static_cast<std::size_t>(size)) {
    fail(path, expected, describe(value));
  }
  Eigen::VectorXd result(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const auto k = static_cast<std::size_t>(i);
    result(i) = number(value[k], path.index(k));
  }
  return result;
}

Eigen::MatrixXd Reader::matrix(const json& value, const JsonPath& path) const {
  if (!value.is_array()) fail(path, "a matrix (an array of rows)", describe(value));
  if (value.empty()) fail(path, "a non-empty matrix", "0x0");
  const std::size_t rows = value.size();
  for (std::size_t r = 0; r < rows; ++r) {
    if (!value[r].is_array())
      fail(path.index(r), "a matrix row (an array of numbers)", describe(value[r]));
  }
  const std::size_t cols = value[0].size();
  for (std::size_t r = 1; r < rows; ++r) {
    if (value[r].size() != cols) {
      fail(path.index(r), "a row of " + count_of(cols, "number") + " (as row 0)",
           std::to_string(value[r].size()));
    }
  }
  if (cols == 0) fail(path, "a non-empty matrix", shape(static_cast<Eigen::Index>(rows), 0));
  Eigen::MatrixXd result(rows, cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      result(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          number(value[r][c], path.index(r).index(c));
    }
  }
  return result;
}

Eigen::MatrixXd Reader::square(const json& value, const JsonPath& path) const {
  Eigen::MatrixXd result = matrix(value, path);
  if (result.rows() != result.cols()) {
    fail(path, "a square matrix", shape(result.rows(), result.cols()));
  }
  return result;
}

/// An n x n matrix, n fixed by the dynamics' first matrix.
Eigen::MatrixXd Reader::matrix_n(const json& value, const JsonPath& path) const {
  Eigen::MatrixXd result = matrix(value, path);
  if (result.rows() != n_ || result.cols() != n_) {
    fail(path, "a " + shape(n_, n_) + " matrix", shape(result.rows(), result.cols()));
  }
  return result;
}

void Reader::check_ordered(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const JsonPath& lower_path) const {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!(lower(i) <= upper(i))) {
      fail(lower_path.index(static_cast<std::size_t>(i)), "lower <= upper",
           format_number(lower(i)) + " > " + format_number(upper(i)));
    }
  }
}

/// Optional `key`: `count` display names (default PREFIX1..PREFIXcount).
std::vector<std::string> Reader::names(const json& root, std::string_view key,
                                       std::string_view prefix, Eigen::Index count,
                                       std::string_view per) const {
  std::vector<std::string> result;
  const auto size = static_cast<std::size_t>(count);
  const auto found = root.find(key);
  if (found == root.end()) {
    for (std::size_t i = 1; i <= size; ++i)
      result.push_back(std::string(prefix) + std::to_string(i));
    return result;
  }
  const JsonPath path = JsonPath{}.key(key);
  if (!found->is_array() || found->size() != size) {
    fail(path, "an array of " + count_of(size, "string") + " (one per " + std::string(per) + ")",
         describe(*found));
  }
  for (std::size_t i = 0; i < size; ++i) result.push_back(string((*found)[i], path.index(i)));
  return result;
}

// ---------------------------------------------------------------------------------------------
// Sections


void Reader::read_format(const json& root) const {
  const auto found = root.find("format");
  if (found != root.end() && !(found->is_string() && found->get<std::string>() == kFormat)) {
    fail(JsonPath{}.key("format"), quote(kFormat), describe(*found));
  }
}

UncertainDynamics Reader::read_dynamics(const json& root) {
  const JsonPath path = JsonPath{}.key("dynamics");
  constexpr std::string_view what = "an object in one of the three dynamics forms";
  const json& dynamics = require(root, JsonPath{}, "dynamics", what);
  expect_object(dynamics, path, what);
  const bool polytope = dynamics.contains("vertices");
  const bool affine = dynamics.contains("affine");
  const bool interval = dynamics.contains("lower") || dynamics.contains("upper");
  constexpr std::string_view forms =
      "one form: {A0, vertices} (polytope), {affine[, A0]} (affine) or {lower, upper[, A0]} "
      "(interval)";
  if (static_cast<int>(polytope) + static_cast<int>(affine) + static_cast<int>(interval) > 1) {
    std::string got;
    if (polytope) got += "vertices";
    if (affine) got += std::string(got.empty() ? "" : " and ") + "affine";
    if (interval) got += std::string(got.empty() ? "" : " and ") + "lower/upper";
    fail(path, forms, got + " together");
  }
  if (polytope) return read_polytope(dynamics, path);
  if (affine) return read_affine(dynamics, path);
  if (interval) return read_interval(dynamics, path);
  // No form: a misspelt key is the likely cause, so name it first.
  check_keys(dynamics, path, {"A0", "vertices", "affine", "lower", "upper"});
  fail(path, forms, dynamics.empty() ? "an empty object" : "only " + keys_of(dynamics));
}

UncertainDynamics Reader::read_polytope(const json& dynamics, const JsonPath& path) {
  check_keys(dynamics, path, {"A0", "vertices"});
  const auto a0_path = path.key("A0");
  Eigen::MatrixXd A0 = square(require(dynamics, path, "A0", "an n x n matrix"), a0_path);
  n_ = A0.rows();
  const auto vertices_path = path.key("vertices");
  const json& list = dynamics.at("vertices");
  const auto expected = "a non-empty array of " + shape(n_, n_) + " matrices";
  if (!list.is_array() || list.empty()) fail(vertices_path, expected, describe(list));
  std::vector<Eigen::MatrixXd> vertices;
  for (std::size_t i = 0; i < list.size(); ++i) {
    vertices.push_back(matrix_n(list[i], vertices_path.index(i)));
  }
  return build(path,
               [&] { return UncertainDynamics::polytope(std::move(A0), std::move(vertices)); });
}

UncertainDynamics Reader::read_affine(const json& dynamics, const JsonPath& path) {
  check_keys(dynamics, path, {"affine", "A0"});
  const auto affine_path = path.key("affine");
  const json& affine = dynamics.at("affine");
  expect_object(affine, affine_path, "an object {A, terms}");
  check_keys(affine, affine_path, {"A", "terms"});
  const Eigen::MatrixXd A =
      square(require(affine, affine_path, "A", "an n x n matrix"), affine_path.key("A"));
  n_ = A.rows();
  const std::vector<AffineTerm> terms = read_terms(affine, affine_path);
  Eigen::MatrixXd A0;  // empty: A(theta_mean)
  if (const auto found = dynamics.find("A0"); found != dynamics.end()) {
    A0 = matrix_n(*found, path.key("A0"));
  }
  return build(path, [&] { return UncertainDynamics::affine(A, terms, A0); });
}

std::vector<AffineTerm> Reader::read_terms(const json& affine, const JsonPath& path) const {
  const auto terms_path = path.key("terms");
  const json& list = require(affine, path, "terms", "an array of terms");
  if (!list.is_array()) fail(terms_path, "an array of terms", describe(list));
  if (list.size() > kMaxAffineParams) {
    fail(terms_path,
         "at most " + std::to_string(kMaxAffineParams) +
             " parameters (the polytope has 2^p corners)",
         count_of(list.size(), "parameter"));
  }
  std::vector<AffineTerm> terms;
  for (std::size_t j = 0; j < list.size(); ++j) {
    terms.push_back(read_term(list[j], terms_path.index(j)));
    for (std::size_t k = 0; k < j; ++k) {
      if (terms[k].param == terms[j].param) {
        fail(terms_path.index(j).key("param"), "a parameter name not used before",
             quote(terms[j].param) + " (already the name of terms[" + std::to_string(k) + "])");
      }
    }
  }
  return terms;
}

AffineTerm Reader::read_term(const json& term, const JsonPath& path) const {
  expect_object(term, path, "an object {param, range, matrix}");
  check_keys(term, path, {"param", "range", "matrix"});
  AffineTerm result;
  const auto param_path = path.key("param");
  result.param = string(require(term, path, "param", "a parameter name"), param_path);
  if (result.param.empty()) fail(param_path, "a non-empty parameter name", "\"\"");
  const auto range_path = path.key("range");
  const Eigen::VectorXd range = vector(require(term, path, "range", "[lo, hi]"), range_path, 2);
  if (!(range(0) <= range(1))) {
    fail(range_path, "lo <= hi", format_number(range(0)) + " > " + format_number(range(1)));
  }
  result.range_lower = range(0);
  result.range_upper = range(1);
  result.matrix = matrix_n(require(term, path, "matrix", "an n x n matrix"), path.key("matrix"));
  return result;
}

UncertainDynamics Reader::read_interval(const json& dynamics, const JsonPath& path) {
  check_keys(dynamics, path, {"lower", "upper", "A0"});
  const auto lower_path = path.key("lower");
  const Eigen::MatrixXd lower =
      square(require(dynamics, path, "lower", "an n x n matrix"), lower_path);
  n_ = lower.rows();
  const Eigen::MatrixXd upper =
      matrix_n(require(dynamics, path, "upper", "an n x n matrix"), path.key("upper"));
  for (Eigen::Index i = 0; i < n_; ++i) {
    check_ordered(lower.row(i).transpose(), upper.row(i).transpose(),
                  lower_path.index(static_cast<std::size_t>(i)));
  }
  Eigen::MatrixXd A0;  // empty: the default of the spec
  if (const auto found = dynamics.find("A0"); found != dynamics.end()) {
    const auto a0_path = path.key("A0");
    A0 = matrix_n(*found, a0_path);
    for (Eigen::Index i = 0; i < n_; ++i) {
      for (Eigen::Index j = 0; j < n_; ++j) {
        if (!(lower(i, j) <= A0(i, j) && A0(i, j) <= upper(i, j))) {
          fail(a0_path.index(static_cast<std::size_t>(i)).index(static_cast<std::size_t>(j)),
               "a value in [lower, upper] = [" + format_number(lower(i, j)) + ", " +
                   format_number(upper(i, j)) + "]",
               format_number(A0(i, j)));
        }
      }
    }
  }
  return build(path, [&] { return UncertainDynamics::interval(lower, upper, A0); });
}

Eigen::MatrixXd Reader::read_B(const json& root) const {
  const auto found = root.find("B");
  if (found == root.end()) return Eigen::MatrixXd::Identity(n_, n_);
  const JsonPath path = JsonPath{}.key("B");
  Eigen::MatrixXd B = matrix(*found, path);
  if (B.rows() != n_) {
    fail(path, "a matrix with n = " + std::to_string(n_) + " rows (n x m)",
         shape(B.rows(), B.cols()));
  }
  return B;
}

InputBounds Reader::read_input(const json& root) const {
  const auto found = root.find("input");
  if (found == root.end()) return InputBounds::zero(m_);
  const JsonPath path = JsonPath{}.key("input");
  expect_object(*found, path, "an object {lower, upper} or {t, lower, upper}");
  check_keys(*found, path, {"t", "lower", "upper"});
  if (found->contains("t")) return read_varying_input(*found, path);
  return read_constant_input(*found, path);
}

InputBounds Reader::read_constant_input(const json& input, const JsonPath& path) const {
  const auto what = "an array of " + count_of(static_cast<std::size_t>(m_), "number");
  const auto lower_path = path.key("lower");
  Eigen::VectorXd lower = vector(require(input, path, "lower", what), lower_path, m_);
  Eigen::VectorXd upper = vector(require(input, path, "upper", what), path.key("upper"), m_);
  check_ordered(lower, upper, lower_path);
  return build(path, [&] { return InputBounds::constant(std::move(lower), std::move(upper)); });
}

InputBounds Reader::read_varying_input(const json& input, const JsonPath& path) const {
  std::vector<double> times = read_times(input, path);
  std::vector<Eigen::VectorXd> lower = read_samples(input, path, "lower", times.size());
  std::vector<Eigen::VectorXd> upper = read_samples(input, path, "upper", times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    check_ordered(lower[k], upper[k], path.key("lower").index(k));
  }
  return build(path, [&] {
    return InputBounds::piecewise_linear(std::move(times), std::move(lower), std::move(upper));
  });
}

std::vector<double> Reader::read_times(const json& input, const JsonPath& path) const {
  const auto t_path = path.key("t");
  const json& list = input.at("t");
  if (!list.is_array() || list.empty()) {
    fail(t_path, "a non-empty array of sample times", describe(list));
  }
  std::vector<double> times;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const double t = number(list[k], t_path.index(k));
    if (k == 0 && t != 0.0)
      fail(t_path.index(k), "0 (the first sample is at t = 0)", format_number(t));
    if (k > 0 && !(t > times.back())) {
      fail(t_path.index(k), "a time > " + format_number(times.back()) + " (strictly increasing)",
           format_number(t));
    }
    times.push_back(t);
  }
  return times;
}

std::vector<Eigen::VectorXd> Reader::read_samples(const json& input, const JsonPath& path,
                                                  std::string_view key, std::size_t count) const {
  const auto key_path = path.key(key);
  const auto expected = "an array of " + count_of(count, "sample") + " (one per time in t)";
  const json& list = require(input, path, key, expected);
  if (!list.is_array() || list.size() != count) fail(key_path, expected, describe(list));
  std::vector<Eigen::VectorXd> samples;
  for (std::size_t k = 0; k < count; ++k) samples.push_back(vector(list[k], key_path.index(k), m_));
  return samples;
}

Box Reader::read_x0(const json& root) const {
  const JsonPath path = JsonPath{}.key("x0");
  constexpr std::string_view what = "an object {\"lower\": [n], \"upper\": [n]}";
  const json& x0 = require(root, JsonPath{}, "x0", what);
  expect_object(x0, path, what);
  check_keys(x0, path, {"lower", "upper"});
  const auto expected = "an array of " + count_of(static_cast<std::size_t>(n_), "number");
  const auto lower_path = path.key("lower");
  Eigen::VectorXd lower = vector(require(x0, path, "lower", expected), lower_path, n_);
  Eigen::VectorXd upper = vector(require(x0, path, "upper", expected), path.key("upper"), n_);
  check_ordered(lower, upper, lower_path);
  return Box{std::move(lower), std::move(upper)};
}

Eigen::VectorXd Reader::read_center(const json& root) const {
  const auto found = root.find("center");
  if (found == root.end()) return Eigen::VectorXd::Zero(n_);
  return vector(*found, JsonPath{}.key("center"), n_);
}

LpvSystem Reader::system(const json& root) {
  if (!root.is_object()) fail(JsonPath{}, "a JSON object (an lpvbox model)", describe(root));
  // The version first: a file of another version may well have other fields.
  read_format(root);
  check_keys(root, JsonPath{},
             {"format", "name", "states", "inputs", "dynamics", "B", "input", "x0", "center",
              "horizon", "dt"});
  UncertainDynamics dynamics = read_dynamics(root);
  Eigen::MatrixXd B = read_B(root);
  m_ = B.cols();
  std::vector<std::string> state_names = names(root, "states", "x", n_, "state");
  std::vector<std::string> input_names = names(root, "inputs", "d", m_, "input, a column of B");
  InputBounds input = read_input(root);
  Box x0 = read_x0(root);
  Eigen::VectorXd center = read_center(root);

  LpvSystem system = build(JsonPath{}, [&] {
    return LpvSystem(std::move(dynamics), std::move(B), std::move(input), std::move(x0),
                     std::move(center));
  });
  if (const auto found = root.find("name"); found != root.end()) {
    system.name = string(*found, JsonPath{}.key("name"));
  }
  system.state_names = std::move(state_names);
  system.input_names = std::move(input_names);
  if (const auto found = root.find("horizon"); found != root.end()) {
    system.horizon = positive(*found, JsonPath{}.key("horizon"));
  }
  if (const auto found = root.find("dt"); found != root.end()) {
    system.dt = positive(*found, JsonPath{}.key("dt"));
  }
  return system;
}

}  // namespace

LpvSystem parse_model(std::string_view json_text, std::string_view source) {
  Reader reader(source);
  return reader.system(reader.parse(json_text));
}

LpvSystem read_model_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw InputError(source + ": (file): expected a readable model file, got no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(source + ": (file): expected a readable model file, got a directory");
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  if (!file.is_open() || file.bad()) {
    throw InputError(source + ": (file): expected a readable model file, got a read error");
  }
  return parse_model(text.str(), source);
}

}  // namespace lpvbox::io
