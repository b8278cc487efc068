// Tests of the model-file reader against spec/model-format.md: every malformed model gives an
// InputError "SOURCE: PATH: expected ..., got ...", and well-formed models give the values
// derived by hand below.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <lpvbox/errors.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#ifndef LPVBOX_SOURCE_DIR
#error "LPVBOX_SOURCE_DIR must be defined (as a string literal) to find examples/models/"
#endif

namespace lpvbox::io {
namespace {

using nlohmann::json;
using testing::ContainsRegex;
using testing::ThrowsMessage;

// n = 2 states, m = 1 input; every field present so that each test breaks exactly one.
constexpr const char* kBase = R"({
  "format": "lpvbox/1",
  "name": "base",
  "states": ["p", "v"],
  "inputs": ["u"],
  "dynamics": {"A0": [[-1, 0], [0, -2]], "vertices": [[[0, 0], [0, 0]], [[0.5, 0], [0, 0]]]},
  "B": [[1], [0]],
  "input": {"lower": [-1], "upper": [1]},
  "x0": {"lower": [0, 0], "upper": [1, 1]},
  "center": [0, 0],
  "horizon": 5,
  "dt": 0.1
})";

/// The base model after `edit`.
std::string edited(const std::function<void(json&)>& edit) {
  json model = json::parse(kBase);
  edit(model);
  return model.dump();
}

/// The base model with an RFC 7386 merge patch applied (null removes a field).
std::string patched(const char* patch) {
  return edited([&](json& model) { model.merge_patch(json::parse(patch)); });
}

/// The base model with its dynamics replaced.
std::string with_dynamics(const char* dynamics) {
  return edited([&](json& model) { model["dynamics"] = json::parse(dynamics); });
}

LpvSystem parse(const std::string& text) { return parse_model(text, "m.json"); }

#define EXPECT_MODEL_ERROR(text, regex)                                  \
  EXPECT_THAT([&] { static_cast<void>(parse_model((text), "m.json")); }, \
              ThrowsMessage<InputError>(ContainsRegex(regex)))

bool contains_matrix(const std::vector<Eigen::MatrixXd>& list, const Eigen::MatrixXd& M) {
  return std::any_of(list.begin(), list.end(), [&](const Eigen::MatrixXd& v) {
    return v.rows() == M.rows() && v.cols() == M.cols() && v.isApprox(M, 1e-12);
  });
}

Eigen::MatrixXd mat2(double a, double b, double c, double d) {
  Eigen::MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

Eigen::VectorXd vec2(double a, double b) { return Eigen::Vector2d(a, b); }

// ---------------------------------------------------------------------------------------------
// The base model is valid (so each error test below fails for its own reason only).

TEST(ModelReader, BaseModelIsValid) {
  const LpvSystem system = parse(kBase);
  EXPECT_EQ(system.state_dimension(), 2);
  EXPECT_EQ(system.input_dimension(), 1);
  EXPECT_EQ(system.name, "base");
  EXPECT_EQ(system.state_names, (std::vector<std::string>{"p", "v"}));
  EXPECT_EQ(system.input_names, (std::vector<std::string>{"u"}));
  EXPECT_DOUBLE_EQ(system.horizon, 5.0);
  EXPECT_DOUBLE_EQ(system.dt, 0.1);
}

// ---------------------------------------------------------------------------------------------
// Malformed files: syntax and root

TEST(ModelReaderError, NotJson) {
  EXPECT_MODEL_ERROR("{\"dynamics\": ",
                     "^m\\.json: \\(root\\): expected JSON, got parse error at line 1, column 14");
}

TEST(ModelReaderError, NotJsonReportsLineAndColumn) {
  EXPECT_MODEL_ERROR("{\n  \"x0\": 1,\n  \"dt\" 1\n}",
                     "^m\\.json: \\(root\\): expected JSON, got parse error at line 3, column 8: ");
}

TEST(ModelReaderError, EmptyText) {
  EXPECT_MODEL_ERROR("",
                     "^m\\.json: \\(root\\): expected JSON, got parse error at line 1, column 1: "
                     ".*unexpected end of input");
}

TEST(ModelReaderError, TrailingGarbage) {
  EXPECT_MODEL_ERROR(std::string(kBase) + " x",
                     "^m\\.json: \\(root\\): expected JSON, got parse error at line 13, column 3: "
                     ".*expected end of input");
}

TEST(ModelReaderError, InvalidUtf8) {
  EXPECT_MODEL_ERROR("{\"name\": \"\xff\"}",
                     "^m\\.json: \\(root\\): expected JSON, got parse error at line 1, column 11: "
                     ".*ill-formed UTF-8 byte; last read: '\"\\\\xff'$");
}

TEST(ModelReaderError, RootNotAnObject) {
  EXPECT_MODEL_ERROR("[1, 2]",
                     "^m\\.json: \\(root\\): expected a JSON object.*, got an array of 2 elements");
}

TEST(ModelReaderError, NumberOverflowIsNotFinite) {
  // nlohmann refuses 1e400 (it would be infinity); the reader locates the literal.
  EXPECT_MODEL_ERROR("{\"dt\": \"1e400\",\n \"horizon\": 1e400}",
                     "^m\\.json: \\(root\\): expected JSON with finite numbers, got number "
                     "overflow at line 2, column 13: 1e400");
}

TEST(ModelReaderError, NegativeNumberOverflowInAMatrix) {
  EXPECT_MODEL_ERROR(R"({"dynamics": {"A0": [[-1e400]], "vertices": [[[0]]]}})",
                     "^m\\.json: \\(root\\): expected JSON with finite numbers, got number "
                     "overflow at line 1, column 23: -1e400");
}

TEST(ModelReaderError, UnknownFormat) {
  EXPECT_MODEL_ERROR(patched(R"({"format": "lpvbox/2"})"),
                     "^m\\.json: format: expected \"lpvbox/1\", got \"lpvbox/2\"$");
}

TEST(ModelReaderError, FormatNotAString) {
  EXPECT_MODEL_ERROR(patched(R"({"format": 1})"),
                     "^m\\.json: format: expected \"lpvbox/1\", got 1$");
}

TEST(ModelReaderError, UnknownRootField) {
  EXPECT_MODEL_ERROR(patched(R"({"horizn": 3})"),
                     "^m\\.json: horizn: unknown field \\(expected one of format, name, states, "
                     "inputs, dynamics, B, input, x0, center, horizon, dt\\)$");
}

TEST(ModelReaderError, UnknownRootFieldWithOddCharacters) {
  EXPECT_MODEL_ERROR(patched(R"({"a.b": 3})"), "^m\\.json: \\[\"a\\.b\"\\]: unknown field");
}

TEST(ModelReaderError, MissingDynamics) {
  EXPECT_MODEL_ERROR(patched(R"({"dynamics": null})"),
                     "^m\\.json: dynamics: expected an object.*, got nothing \\(missing field\\)");
}

TEST(ModelReaderError, MissingX0) {
  EXPECT_MODEL_ERROR(patched(R"({"x0": null})"),
                     "^m\\.json: x0: expected an object.*, got nothing \\(missing field\\)");
}

TEST(ModelReaderError, NameNotAString) {
  EXPECT_MODEL_ERROR(patched(R"({"name": ["a"]})"),
                     "^m\\.json: name: expected a string, got an array of 1 element$");
}

// ---------------------------------------------------------------------------------------------
// Malformed files: dynamics

TEST(ModelReaderError, DynamicsNotAnObject) {
  EXPECT_MODEL_ERROR(with_dynamics("[[-1]]"),
                     "^m\\.json: dynamics: expected an object.*, got an array of 1 element");
}

TEST(ModelReaderError, UnknownDynamicsField) {
  EXPECT_MODEL_ERROR(
      with_dynamics(R"({"A0": [[-1]], "vertices": [[[0]]], "foo": 1})"),
      "^m\\.json: dynamics\\.foo: unknown field \\(expected one of A0, vertices\\)$");
}

TEST(ModelReaderError, AmbiguousDynamics) {
  EXPECT_MODEL_ERROR(
      with_dynamics(R"({"A0": [[-1]], "vertices": [[[0]]], "lower": [[-1]]})"),
      "^m\\.json: dynamics: expected one form: .*, got vertices and lower/upper together$");
}

TEST(ModelReaderError, NoDynamicsForm) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1]]})"),
                     "^m\\.json: dynamics: expected one form: .*, got only \"A0\"$");
}

TEST(ModelReaderError, MisspeltDynamicsFieldIsNamed) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1]], "vertex": [[[0]]]})"),
                     "^m\\.json: dynamics\\.vertex: unknown field \\(expected one of A0, "
                     "vertices, affine, lower, upper\\)$");
}

TEST(ModelReaderError, PolytopeMissingA0) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0: expected an n x n matrix, got nothing");
}

TEST(ModelReaderError, A0NotSquare) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1, 0]], "vertices": [[[0, 0]]]})"),
                     "^m\\.json: dynamics\\.A0: expected a square matrix, got 1x2$");
}

TEST(ModelReaderError, VertexWrongShape) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1.5]], "vertices": [[[0]], [[0, 1]]]})"),
                     "^m\\.json: dynamics\\.vertices\\[1\\]: expected a 1x1 matrix, got 1x2$");
}

TEST(ModelReaderError, VertexWrongShapeFor4States) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[0,0,0,0],[0,0,0,0],[0,0,0,0],[0,0,0,0]],
                        "vertices": [[[0,0,0,0],[0,0,0,0],[0,0,0,0],[0,0,0,0]],
                                     [[0,0,0,0],[0,0,0,0],[0,0,0,0],[0,0,0,0]],
                                     [[0,0,0],[0,0,0],[0,0,0],[0,0,0]]]})"),
                     "^m\\.json: dynamics\\.vertices\\[2\\]: expected a 4x4 matrix, got 4x3$");
}

TEST(ModelReaderError, RaggedRows) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1, 0], [0]], "vertices": [[[0, 0], [0, 0]]]})"),
                     "^m\\.json: dynamics\\.A0\\[1\\]: expected a row of 2 numbers \\(as row 0\\), "
                     "got 1$");
}

TEST(ModelReaderError, MatrixGivenAsVector) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [-1], "vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0\\[0\\]: expected a matrix row.*, got -1$");
}

TEST(ModelReaderError, MatrixGivenAsNumber) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": -1, "vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0: expected a matrix \\(an array of rows\\), got -1$");
}

TEST(ModelReaderError, EmptyMatrix) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [], "vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0: expected a non-empty matrix, got 0x0$");
}

TEST(ModelReaderError, MatrixOfEmptyRows) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[]], "vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0: expected a non-empty matrix, got 1x0$");
}

TEST(ModelReaderError, MatrixEntryNotANumber) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [["a"]], "vertices": [[[0]]]})"),
                     "^m\\.json: dynamics\\.A0\\[0\\]\\[0\\]: expected a number, got \"a\"$");
}

TEST(ModelReaderError, BooleanIsNotANumber) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1]], "vertices": [[[true]]]})"),
                     "^m\\.json: dynamics\\.vertices\\[0\\]\\[0\\]\\[0\\]: expected a number, "
                     "got true$");
}

TEST(ModelReaderError, EmptyVertexList) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"A0": [[-1]], "vertices": []})"),
                     "^m\\.json: dynamics\\.vertices: expected a non-empty array of 1x1 "
                     "matrices, got an empty array$");
}

TEST(ModelReaderError, IntervalLowerAboveUpper) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"lower": [[-1, 2], [0, -1]], "upper": [[0, 1], [0, 0]]})"),
                     "^m\\.json: dynamics\\.lower\\[0\\]\\[1\\]: expected lower <= upper, "
                     "got 2 > 1$");
}

TEST(ModelReaderError, IntervalMissingUpper) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"lower": [[-1]]})"),
                     "^m\\.json: dynamics\\.upper: expected an n x n matrix, got nothing");
}

TEST(ModelReaderError, IntervalUpperWrongShape) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"lower": [[-1, 0], [0, -1]], "upper": [[0, 0]]})"),
                     "^m\\.json: dynamics\\.upper: expected a 2x2 matrix, got 1x2$");
}

TEST(ModelReaderError, IntervalA0OutsideBox) {
  EXPECT_MODEL_ERROR(
      with_dynamics(R"({"lower": [[-2, -1], [0, -3]], "upper": [[-1, 0], [1, -2]],
                        "A0": [[-1.5, 0.5], [0, -2.5]]})"),
      "^m\\.json: dynamics\\.A0\\[0\\]\\[1\\]: expected a value in \\[lower, upper\\] = "
      "\\[-1, 0\\], got 0\\.5$");
}

TEST(ModelReaderError, UnknownIntervalField) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"lower": [[-1]], "upper": [[0]], "Upper": [[0]]})"),
                     "^m\\.json: dynamics\\.Upper: unknown field \\(expected one of lower, upper, "
                     "A0\\)$");
}

// ---------------------------------------------------------------------------------------------
// Malformed files: affine dynamics

std::string affine_with_terms(const std::string& terms) {
  return edited([&](json& model) {
    model["dynamics"] =
        json::parse(R"({"affine": {"A": [[-1, 0], [0, -2]], "terms": )" + terms + "}}");
  });
}

TEST(ModelReaderError, AffineRangeReversed) {
  EXPECT_MODEL_ERROR(
      affine_with_terms(R"([{"param": "a", "range": [2, 1], "matrix": [[1, 0], [0, 0]]}])"),
      "^m\\.json: dynamics\\.affine\\.terms\\[0\\]\\.range: expected lo <= hi, got 2 > 1$");
}

TEST(ModelReaderError, AffineRangeWrongLength) {
  EXPECT_MODEL_ERROR(
      affine_with_terms(R"([{"param": "a", "range": [0, 1, 2], "matrix": [[1, 0], [0, 0]]}])"),
      "^m\\.json: dynamics\\.affine\\.terms\\[0\\]\\.range: expected an array of 2 numbers, "
      "got an array of 3 elements$");
}

TEST(ModelReaderError, AffineTooManyParameters) {
  json terms = json::array();
  for (int j = 0; j < 21; ++j) {
    terms.push_back(
        {{"param", "t" + std::to_string(j)}, {"range", {0, 1}}, {"matrix", {{1, 0}, {0, 0}}}});
  }
  EXPECT_MODEL_ERROR(affine_with_terms(terms.dump()),
                     "^m\\.json: dynamics\\.affine\\.terms: expected at most 20 parameters "
                     "\\(the polytope has 2\\^p corners\\), got 21 parameters$");
}

TEST(ModelReaderError, AffineDuplicateParameter) {
  EXPECT_MODEL_ERROR(
      affine_with_terms(R"([{"param": "a", "range": [0, 1], "matrix": [[1, 0], [0, 0]]},
                            {"param": "b", "range": [0, 1], "matrix": [[0, 1], [0, 0]]},
                            {"param": "a", "range": [0, 1], "matrix": [[0, 0], [1, 0]]}])"),
      "^m\\.json: dynamics\\.affine\\.terms\\[2\\]\\.param: expected a parameter name not used "
      "before, got \"a\" \\(already the name of terms\\[0\\]\\)$");
}

TEST(ModelReaderError, AffineUnknownField) {
  EXPECT_MODEL_ERROR(
      with_dynamics(R"({"affine": {"A": [[-1]], "terms": [], "B": [[1]]}})"),
      "^m\\.json: dynamics\\.affine\\.B: unknown field \\(expected one of A, terms\\)$");
}

TEST(ModelReaderError, AffineUnknownDynamicsField) {
  EXPECT_MODEL_ERROR(
      with_dynamics(R"({"affine": {"A": [[-1]], "terms": []}, "vertices0": 1})"),
      "^m\\.json: dynamics\\.vertices0: unknown field \\(expected one of affine, A0\\)$");
}

TEST(ModelReaderError, AffineTermUnknownField) {
  EXPECT_MODEL_ERROR(
      affine_with_terms(
          R"([{"param": "a", "range": [0, 1], "matrix": [[1, 0], [0, 0]], "ragne": [0, 1]}])"),
      "^m\\.json: dynamics\\.affine\\.terms\\[0\\]\\.ragne: unknown field \\(expected one of "
      "param, range, matrix\\)$");
}

TEST(ModelReaderError, AffineTermMatrixWrongShape) {
  EXPECT_MODEL_ERROR(
      affine_with_terms(R"([{"param": "a", "range": [0, 1], "matrix": [[1]]}])"),
      "^m\\.json: dynamics\\.affine\\.terms\\[0\\]\\.matrix: expected a 2x2 matrix, got 1x1$");
}

TEST(ModelReaderError, AffineTermMissingParam) {
  EXPECT_MODEL_ERROR(affine_with_terms(R"([{"range": [0, 1], "matrix": [[1, 0], [0, 0]]}])"),
                     "^m\\.json: dynamics\\.affine\\.terms\\[0\\]\\.param: expected a parameter "
                     "name, got nothing \\(missing field\\)$");
}

TEST(ModelReaderError, AffineMissingA) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"affine": {"terms": []}})"),
                     "^m\\.json: dynamics\\.affine\\.A: expected an n x n matrix, got nothing");
}

TEST(ModelReaderError, AffineA0WrongShape) {
  EXPECT_MODEL_ERROR(with_dynamics(R"({"affine": {"A": [[-1, 0], [0, -1]], "terms": []},
                                       "A0": [[-1]]})"),
                     "^m\\.json: dynamics\\.A0: expected a 2x2 matrix, got 1x1$");
}

// ---------------------------------------------------------------------------------------------
// Malformed files: names, B, input, x0, center, horizon, dt

TEST(ModelReaderError, StatesCountMismatch) {
  EXPECT_MODEL_ERROR(patched(R"({"states": ["p", "v", "a"]})"),
                     "^m\\.json: states: expected an array of 2 strings \\(one per state\\), "
                     "got an array of 3 elements$");
}

TEST(ModelReaderError, StateNameNotAString) {
  EXPECT_MODEL_ERROR(patched(R"({"states": ["p", 2]})"),
                     "^m\\.json: states\\[1\\]: expected a string, got 2$");
}

TEST(ModelReaderError, InputsCountMismatch) {
  EXPECT_MODEL_ERROR(patched(R"({"inputs": ["u", "w"]})"),
                     "^m\\.json: inputs: expected an array of 1 string .*, got an array of 2 "
                     "elements$");
}

TEST(ModelReaderError, InputsCountMismatchWithDefaultB) {
  // Without B, m = n = 2.
  EXPECT_MODEL_ERROR(edited([](json& model) {
                       model.erase("B");
                       model.erase("input");
                     }),
                     "^m\\.json: inputs: expected an array of 2 strings .*, got an array of 1 "
                     "element$");
}

TEST(ModelReaderError, BWrongRowCount) {
  EXPECT_MODEL_ERROR(patched(R"({"B": [[1], [0], [0]]})"),
                     "^m\\.json: B: expected a matrix with n = 2 rows \\(n x m\\), got 3x1$");
}

TEST(ModelReaderError, InputWrongSize) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"lower": [-1, -1]}})"),
                     "^m\\.json: input\\.lower: expected an array of 1 number, got an array of 2 "
                     "elements$");
}

TEST(ModelReaderError, InputLowerAboveUpper) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"lower": [0.5], "upper": [0.25]}})"),
                     "^m\\.json: input\\.lower\\[0\\]: expected lower <= upper, got 0\\.5 > "
                     "0\\.25$");
}

TEST(ModelReaderError, InputUnknownField) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"lo": [0]}})"),
                     "^m\\.json: input\\.lo: unknown field \\(expected one of t, lower, upper\\)$");
}

TEST(ModelReaderError, InputMissingUpper) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"upper": null}})"),
                     "^m\\.json: input\\.upper: expected an array of 1 number, got nothing");
}

TEST(ModelReaderError, TimeVaryingInputFirstTimeNotZero) {
  EXPECT_MODEL_ERROR(
      patched(R"({"input": {"t": [0.5, 1], "lower": [[0], [0]], "upper": [[1], [1]]}})"),
      "^m\\.json: input\\.t\\[0\\]: expected 0 \\(the first sample is at t = 0\\), got 0\\.5$");
}

TEST(ModelReaderError, TimeVaryingInputTimesNotIncreasing) {
  EXPECT_MODEL_ERROR(
      patched(R"({"input": {"t": [0, 1, 1], "lower": [[0], [0], [0]],
                            "upper": [[1], [1], [1]]}})"),
      "^m\\.json: input\\.t\\[2\\]: expected a time > 1 \\(strictly increasing\\), got 1$");
}

TEST(ModelReaderError, TimeVaryingInputSampleCountMismatch) {
  EXPECT_MODEL_ERROR(
      patched(R"({"input": {"t": [0, 1, 2], "lower": [[0], [0]], "upper": [[1], [1], [1]]}})"),
      "^m\\.json: input\\.lower: expected an array of 3 samples \\(one per time in t\\), got an "
      "array of 2 elements$");
}

TEST(ModelReaderError, TimeVaryingInputLowerAboveUpperAtASample) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"t": [0, 1, 2], "lower": [[0], [0], [3]],
                            "upper": [[1], [1], [2]]}})"),
                     "^m\\.json: input\\.lower\\[2\\]\\[0\\]: expected lower <= upper, got 3 > 2$");
}

TEST(ModelReaderError, TimeVaryingInputSampleWrongSize) {
  EXPECT_MODEL_ERROR(
      patched(R"({"input": {"t": [0, 1], "lower": [[0], [0, 0]], "upper": [[1], [1]]}})"),
      "^m\\.json: input\\.lower\\[1\\]: expected an array of 1 number, got an array of 2 "
      "elements$");
}

TEST(ModelReaderError, TimeVaryingInputEmptyTimes) {
  EXPECT_MODEL_ERROR(patched(R"({"input": {"t": [], "lower": [], "upper": []}})"),
                     "^m\\.json: input\\.t: expected a non-empty array of sample times, got an "
                     "empty array$");
}

TEST(ModelReaderError, X0LowerAboveUpper) {
  EXPECT_MODEL_ERROR(patched(R"({"x0": {"lower": [0, 2], "upper": [1, 1]}})"),
                     "^m\\.json: x0\\.lower\\[1\\]: expected lower <= upper, got 2 > 1$");
}

TEST(ModelReaderError, X0WrongSize) {
  EXPECT_MODEL_ERROR(patched(R"({"x0": {"upper": [1, 1, 1]}})"),
                     "^m\\.json: x0\\.upper: expected an array of 2 numbers, got an array of 3 "
                     "elements$");
}

TEST(ModelReaderError, X0UnknownField) {
  EXPECT_MODEL_ERROR(patched(R"({"x0": {"uper": [1, 1]}})"),
                     "^m\\.json: x0\\.uper: unknown field \\(expected one of lower, upper\\)$");
}

TEST(ModelReaderError, X0MissingUpper) {
  EXPECT_MODEL_ERROR(patched(R"({"x0": {"upper": null}})"),
                     "^m\\.json: x0\\.upper: expected an array of 2 numbers, got nothing");
}

TEST(ModelReaderError, CenterWrongSize) {
  EXPECT_MODEL_ERROR(patched(R"({"center": [1]})"),
                     "^m\\.json: center: expected an array of 2 numbers, got an array of 1 "
                     "element$");
}

TEST(ModelReaderError, DtNegative) {
  EXPECT_MODEL_ERROR(patched(R"({"dt": -0.1})"),
                     "^m\\.json: dt: expected a number > 0, got -0\\.1$");
}

TEST(ModelReaderError, DtZero) {
  EXPECT_MODEL_ERROR(patched(R"({"dt": 0})"), "^m\\.json: dt: expected a number > 0, got 0$");
}

TEST(ModelReaderError, HorizonNegative) {
  EXPECT_MODEL_ERROR(patched(R"({"horizon": -10})"),
                     "^m\\.json: horizon: expected a number > 0, got -10$");
}

TEST(ModelReaderError, HorizonNotANumber) {
  EXPECT_MODEL_ERROR(patched(R"({"horizon": "10"})"),
                     "^m\\.json: horizon: expected a number > 0, got \"10\"$");
}

TEST(ModelReaderError, MissingFileNamesThePath) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "lpvbox-no-such-model.json";
  std::filesystem::remove(path);
  EXPECT_THAT([&] { static_cast<void>(read_model_file(path)); },
              ThrowsMessage<InputError>(ContainsRegex("lpvbox-no-such-model\\.json: \\(file\\): "
                                                      "expected a readable model file, got no "
                                                      "such file")));
}

TEST(ModelReaderError, FileErrorsNameTheFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "lpvbox-test-bad-model.json";
  {
    std::ofstream file(path);
    file << patched(R"({"dt": -1})");
  }
  EXPECT_THAT([&] { static_cast<void>(read_model_file(path)); },
              ThrowsMessage<InputError>(ContainsRegex("^" + path.string() + ": dt: expected")));
  std::filesystem::remove(path);
}

// ---------------------------------------------------------------------------------------------
// Well-formed files, values derived by hand

constexpr const char* kMotivatingExample = R"({
  "format": "lpvbox/1",
  "name": "motivating-example",
  "states": ["x"],
  "dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]], [[1.0]]]},
  "B": [[1.0]],
  "input": {"lower": [-0.1], "upper": [0.1]},
  "x0": {"lower": [1.0], "upper": [1.1]},
  "horizon": 10.0,
  "dt": 0.01
})";

TEST(ModelReader, MotivatingExamplePolytope) {
  const LpvSystem system = parse(kMotivatingExample);
  const UncertainDynamics& d = system.dynamics();
  EXPECT_EQ(d.form(), DynamicsForm::polytope);
  ASSERT_EQ(d.dimension(), 1);
  EXPECT_DOUBLE_EQ(d.A0()(0, 0), -1.5);
  ASSERT_EQ(d.vertices().size(), 2U);
  // Delta A_+ = 0^+ + 1^+ = 1, Delta A_- = 0^- + 1^- = 0.
  EXPECT_DOUBLE_EQ(d.delta_plus()(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(d.delta_minus()(0, 0), 0.0);
  // Hull [min(-1.5 + 0, -1.5 + 1), max(...)] = [-1.5, -0.5].
  EXPECT_DOUBLE_EQ(d.hull().lower(0, 0), -1.5);
  EXPECT_DOUBLE_EQ(d.hull().upper(0, 0), -0.5);
  EXPECT_EQ(system.name, "motivating-example");
  EXPECT_EQ(system.state_names, std::vector<std::string>{"x"});
  EXPECT_EQ(system.input_names, std::vector<std::string>{"d1"});
  EXPECT_DOUBLE_EQ(system.B()(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(system.x0().lower(0), 1.0);
  EXPECT_DOUBLE_EQ(system.x0().upper(0), 1.1);
  ASSERT_TRUE(system.input().is_constant());
  EXPECT_DOUBLE_EQ(system.input().at(3.0).lower(0), -0.1);
  EXPECT_DOUBLE_EQ(system.input().at(3.0).upper(0), 0.1);
  EXPECT_DOUBLE_EQ(system.horizon, 10.0);
  EXPECT_DOUBLE_EQ(system.dt, 0.01);
}

TEST(ModelReader, MotivatingExampleIntervalForm) {
  const LpvSystem scalar = parse(R"({
    "dynamics": {"lower": [[-1.5]], "upper": [[-0.5]]},
    "B": [[1.0]], "input": {"lower": [-0.1], "upper": [0.1]},
    "x0": {"lower": [1.0], "upper": [1.1]}})");
  const UncertainDynamics& s = scalar.dynamics();
  EXPECT_EQ(s.form(), DynamicsForm::interval);
  EXPECT_TRUE(s.vertices().empty());
  // Default A0 = lower (no off-diagonal entry) = -1.5, as in the paper.
  EXPECT_DOUBLE_EQ(s.A0()(0, 0), -1.5);
  EXPECT_DOUBLE_EQ(s.delta_plus()(0, 0), 1.0);   // -0.5 - (-1.5)
  EXPECT_DOUBLE_EQ(s.delta_minus()(0, 0), 0.0);  // -1.5 - (-1.5)
  EXPECT_DOUBLE_EQ(s.hull().lower(0, 0), -1.5);
  EXPECT_DOUBLE_EQ(s.hull().upper(0, 0), -0.5);
}

TEST(ModelReader, AffineTwoParametersGivesFourCorners) {
  // A = [[-2, 1], [0, -3]], theta1 in [0, 2] on M1 = e1 e1^T, theta2 in [-1, 1] on M2 = [[0, 1],
  // [1, 0]]. theta_mean = (1, 0): A0 = A + M1 = [[-1, 1], [0, -3]]. Vertices A(theta_v) - A0 =
  // (theta1 - 1) M1 + theta2 M2 = +-M1 +-M2.
  const LpvSystem system = parse(with_dynamics(R"({"affine": {"A": [[-2, 1], [0, -3]], "terms": [
      {"param": "theta1", "range": [0, 2], "matrix": [[1, 0], [0, 0]]},
      {"param": "theta2", "range": [-1, 1], "matrix": [[0, 1], [1, 0]]}]}})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_EQ(d.form(), DynamicsForm::affine);
  EXPECT_TRUE(d.A0().isApprox(mat2(-1, 1, 0, -3)));
  ASSERT_EQ(d.vertices().size(), 4U);
  for (const double s1 : {-1.0, 1.0}) {
    for (const double s2 : {-1.0, 1.0}) {
      EXPECT_TRUE(contains_matrix(d.vertices(), mat2(s1, s2, s2, 0))) << s1 << " " << s2;
    }
  }
  // Each nonzero entry is +1 on two vertices and -1 on the other two.
  EXPECT_TRUE(d.delta_plus().isApprox(mat2(2, 2, 2, 0)));
  EXPECT_TRUE(d.delta_minus().isApprox(mat2(2, 2, 2, 0)));
  // Hull: A0 +- 1 on the nonzero entries of the vertices.
  EXPECT_TRUE(d.hull().lower.isApprox(mat2(-2, 0, -1, -3)));
  EXPECT_TRUE(d.hull().upper.isApprox(mat2(0, 2, 1, -3)));
}

TEST(ModelReader, AffineZeroTermRemovesDuplicateCorners) {
  // theta2 multiplies a zero matrix: the 4 corners give only 2 distinct vertices, +-M1.
  const LpvSystem system = parse(with_dynamics(R"({"affine": {"A": [[-2, 1], [0, -3]], "terms": [
      {"param": "theta1", "range": [0, 2], "matrix": [[1, 0], [0, 0]]},
      {"param": "theta2", "range": [-1, 1], "matrix": [[0, 0], [0, 0]]}]}})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_TRUE(d.A0().isApprox(mat2(-1, 1, 0, -3)));
  ASSERT_EQ(d.vertices().size(), 2U);
  EXPECT_TRUE(contains_matrix(d.vertices(), mat2(-1, 0, 0, 0)));
  EXPECT_TRUE(contains_matrix(d.vertices(), mat2(1, 0, 0, 0)));
}

TEST(ModelReader, AffineWithGivenA0) {
  // A0 = A: vertices theta1 M1 for theta1 in {0, 2} = {0, 2 M1}.
  const LpvSystem system = parse(with_dynamics(R"({"affine": {"A": [[-2, 1], [0, -3]], "terms": [
      {"param": "theta1", "range": [0, 2], "matrix": [[1, 0], [0, 0]]}]},
      "A0": [[-2, 1], [0, -3]]})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_TRUE(d.A0().isApprox(mat2(-2, 1, 0, -3)));
  ASSERT_EQ(d.vertices().size(), 2U);
  EXPECT_TRUE(contains_matrix(d.vertices(), mat2(0, 0, 0, 0)));
  EXPECT_TRUE(contains_matrix(d.vertices(), mat2(2, 0, 0, 0)));
}

TEST(ModelReader, AffineWithoutTermsIsOneZeroVertex) {
  const LpvSystem system = parse(with_dynamics(R"({"affine": {"A": [[-2, 1], [0, -3]],
                                                              "terms": []}})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_TRUE(d.A0().isApprox(mat2(-2, 1, 0, -3)));
  ASSERT_EQ(d.vertices().size(), 1U);
  EXPECT_TRUE(d.vertices().front().isZero());
}

TEST(ModelReader, IntervalDefaultA0RaisesNegativeOffDiagonals) {
  // (0,1): lower -1 < 0 raised to min(0, 0.5) = 0; (1,0): lower -2 raised to min(0, -1) = -1;
  // the diagonal stays. A0 = [[-3, 0], [-1, -4]].
  const LpvSystem system =
      parse(with_dynamics(R"({"lower": [[-3, -1], [-2, -4]], "upper": [[-2, 0.5], [-1, -3]]})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_EQ(d.form(), DynamicsForm::interval);
  EXPECT_TRUE(d.A0().isApprox(mat2(-3, 0, -1, -4)));
  EXPECT_TRUE(d.delta_plus().isApprox(mat2(1, 0.5, 0, 1)));  // upper - A0
  EXPECT_TRUE(d.delta_minus().isApprox(mat2(0, 1, 1, 0)));   // A0 - lower
  EXPECT_TRUE(d.hull().lower.isApprox(mat2(-3, -1, -2, -4)));
  EXPECT_TRUE(d.hull().upper.isApprox(mat2(-2, 0.5, -1, -3)));
}

TEST(ModelReader, IntervalDefaultA0KeepsNonNegativeOffDiagonals) {
  const LpvSystem system =
      parse(with_dynamics(R"({"lower": [[-1, 0.2], [0, -2]], "upper": [[0, 0.3], [0, -1]]})"));
  EXPECT_TRUE(system.dynamics().A0().isApprox(mat2(-1, 0.2, 0, -2)));
}

TEST(ModelReader, IntervalGivenA0) {
  const LpvSystem system = parse(with_dynamics(R"({"lower": [[-2, -1], [0, -3]],
      "upper": [[-1, 0], [1, -2]], "A0": [[-1.5, -0.5], [0.5, -2.5]]})"));
  const UncertainDynamics& d = system.dynamics();
  EXPECT_TRUE(d.A0().isApprox(mat2(-1.5, -0.5, 0.5, -2.5)));
  EXPECT_TRUE(d.delta_plus().isApprox(mat2(0.5, 0.5, 0.5, 0.5)));
  EXPECT_TRUE(d.delta_minus().isApprox(mat2(0.5, 0.5, 0.5, 0.5)));
}

TEST(ModelReader, TimeVaryingInput) {
  // n = m = 2 (default B). Samples at t = 0, 1, 3; the second component is known on [0, 1].
  const LpvSystem system = parse(R"({
    "dynamics": {"A0": [[-1, 0], [0, -1]], "vertices": [[[0, 0], [0, 0]]]},
    "input": {"t": [0, 1, 3],
              "lower": [[-1, 0.5], [-3, 1], [-2, 1]],
              "upper": [[1, 0.5], [3, 1], [2, 4]]},
    "x0": {"lower": [0, 0], "upper": [0, 0]}})");
  const InputBounds& input = system.input();
  EXPECT_FALSE(input.is_constant());
  ASSERT_EQ(input.dimension(), 2);
  const Box at_sample = input.at(1.0);
  EXPECT_TRUE(at_sample.lower.isApprox(vec2(-3, 1)));
  EXPECT_TRUE(at_sample.upper.isApprox(vec2(3, 1)));
  // Halfway between t = 0 and t = 1: the mean of the two samples.
  const Box early = input.at(0.5);
  EXPECT_TRUE(early.lower.isApprox(vec2(-2, 0.75)));
  EXPECT_TRUE(early.upper.isApprox(vec2(2, 0.75)));
  // Halfway between t = 1 and t = 3.
  const Box middle = input.at(2.0);
  EXPECT_TRUE(middle.lower.isApprox(vec2(-2.5, 1)));
  EXPECT_TRUE(middle.upper.isApprox(vec2(2.5, 2.5)));
  // Held constant after the last sample.
  const Box late = input.at(10.0);
  EXPECT_TRUE(late.lower.isApprox(vec2(-2, 1)));
  EXPECT_TRUE(late.upper.isApprox(vec2(2, 4)));
}

TEST(ModelReader, Defaults) {
  const LpvSystem system = parse(R"({
    "dynamics": {"A0": [[-1, 0], [0, -2]], "vertices": [[[0, 0], [0, 0]]]},
    "x0": {"lower": [0, 0], "upper": [1, 1]}})");
  EXPECT_EQ(system.name, "lpv-system");
  EXPECT_EQ(system.state_names, (std::vector<std::string>{"x1", "x2"}));
  EXPECT_EQ(system.input_names, (std::vector<std::string>{"d1", "d2"}));
  EXPECT_EQ(system.input_dimension(), 2);
  EXPECT_TRUE(system.B().isApprox(Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_DOUBLE_EQ(system.horizon, 10.0);
  EXPECT_DOUBLE_EQ(system.dt, 0.01);
  EXPECT_TRUE(system.center().isZero());
  EXPECT_EQ(system.center().size(), 2);
  // No input: d = 0.
  EXPECT_TRUE(system.input().is_constant());
  EXPECT_TRUE(system.input().at(0.0).lower.isZero());
  EXPECT_TRUE(system.input().at(0.0).upper.isZero());
}

TEST(ModelReader, CenterBAndInputNames) {
  const LpvSystem system = parse(patched(R"({"center": [1, 2], "B": [[1, 0], [0, 1]],
      "inputs": ["steer", "wind"], "input": {"lower": [0, -1], "upper": [0, 1]}})"));
  EXPECT_TRUE(system.center().isApprox(vec2(1, 2)));
  EXPECT_EQ(system.input_dimension(), 2);
  EXPECT_EQ(system.input_names, (std::vector<std::string>{"steer", "wind"}));
  // A known input is an interval of zero width.
  EXPECT_DOUBLE_EQ(system.input().at(0.0).lower(0), 0.0);
  EXPECT_DOUBLE_EQ(system.input().at(0.0).upper(0), 0.0);
}

TEST(ModelReader, IntegersAndLargeIntegersAreNumbers) {
  const LpvSystem system = parse(patched(R"({"horizon": 123456789012345678901234567890})"));
  EXPECT_DOUBLE_EQ(system.horizon, 1.2345678901234568e+29);
}

TEST(ModelReader, DuplicateKeysKeepTheLastValue) {
  // nlohmann keeps the last of repeated keys; documented, not an error.
  const LpvSystem system = parse(R"({"dt": 1, "dt": 0.5,
    "dynamics": {"A0": [[-1]], "vertices": [[[0]]]}, "x0": {"lower": [0], "upper": [0]}})");
  EXPECT_DOUBLE_EQ(system.dt, 0.5);
}

TEST(ModelReader, ReadsAFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "lpvbox-test-motivating.json";
  {
    std::ofstream file(path);
    file << kMotivatingExample;
  }
  const LpvSystem system = read_model_file(path);
  EXPECT_EQ(system.name, "motivating-example");
  std::filesystem::remove(path);
}

TEST(ModelReader, EveryExampleModelParses) {
  const std::filesystem::path dir = std::filesystem::path(LPVBOX_SOURCE_DIR) / "examples/models";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(static_cast<void>(read_model_file(entry.path())));
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(ModelReader, MotivatingExampleFileIsTheSpecExample) {
  const LpvSystem system = read_model_file(std::filesystem::path(LPVBOX_SOURCE_DIR) /
                                           "examples/models/motivating-example.json");
  const LpvSystem inline_system = parse(kMotivatingExample);
  EXPECT_EQ(system.name, inline_system.name);
  EXPECT_TRUE(system.dynamics().A0().isApprox(inline_system.dynamics().A0()));
  EXPECT_EQ(system.dynamics().vertices().size(), 2U);
  EXPECT_TRUE(system.x0().lower.isApprox(inline_system.x0().lower));
  EXPECT_TRUE(system.x0().upper.isApprox(inline_system.x0().upper));
  const LpvSystem interval = read_model_file(std::filesystem::path(LPVBOX_SOURCE_DIR) /
                                             "examples/models/motivating-example-interval.json");
  EXPECT_EQ(interval.dynamics().form(), DynamicsForm::interval);
  EXPECT_TRUE(interval.dynamics().hull().lower.isApprox(system.dynamics().hull().lower));
  EXPECT_TRUE(interval.dynamics().hull().upper.isApprox(system.dynamics().hull().upper));
  EXPECT_TRUE(interval.dynamics().A0().isApprox(system.dynamics().A0()));
}

}  // namespace
}  // namespace lpvbox::io
