#pragma once
// Internal to the library: the pieces of the file readers' messages, "SOURCE: PATH: expected
// ..., got ...", and the common base of the readers (JsonReader), shared by io/model_reader.cpp
// and highway/traffic/scenario_reader.cpp. Not installed.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace lpvbox::io::detail {

using nlohmann::json;

/// Long strings and keys are cut in messages so that one error stays one line.
inline constexpr std::size_t kMaxQuoted = 40;
inline constexpr std::string_view kMissing = "nothing (missing field)";

/// A JSON path such as "dynamics.vertices[2]"; the empty path prints as "(root)".
class JsonPath {
 public:
  JsonPath() = default;  ///< the root
  JsonPath key(std::string_view name) const;
  JsonPath index(std::size_t i) const { return JsonPath{text_ + '[' + std::to_string(i) + ']'}; }
  std::string str() const { return text_.empty() ? "(root)" : text_; }

 private:
  explicit JsonPath(std::string text) : text_(std::move(text)) {}
  std::string text_;
};

/// A JSON string literal, invalid UTF-8 replaced, cut to kMaxQuoted characters.
std::string quote(std::string_view text);
/// Shortest round-trip text of a double ("-0.1", "2", "1e+300").
std::string format_number(double value);
/// What a value is, for the "got ..." part of a message.
std::string describe(const json& value);
std::string join(std::initializer_list<std::string_view> words, std::string_view separator);
/// The keys of an object, quoted, comma-separated.
std::string keys_of(const json& object);
/// Text safe to print on one line (control characters escaped, cut).
std::string printable(std::string_view text);
/// Line and column (1-based) of the byte at `offset` (one past the end counts as a column).
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset);
/// Line and column (1-based) of the first number token `token` outside strings, or {0, 0}.
std::pair<std::size_t, std::size_t> locate_number(std::string_view text, std::string_view token);

/// What every file reader does the same way: parse with located errors, fail with
/// "SOURCE: PATH: expected ..., got ..." (an InputError), refuse unknown keys, require fields.
class JsonReader {
 public:
  /// `source` names the origin (a file name) in every message.
  explicit JsonReader(std::string_view source) : source_(source) {}

  /// Parses `text`. Duplicate keys are not an error (nlohmann keeps the last value).
  /// @throws InputError "SOURCE: (root): expected JSON, got parse error at line L, column C:
  ///   ..." and, for a number beyond a double (1e400), "expected JSON with finite numbers, got
  ///   number overflow at line L, column C: TOKEN ...".
  [[nodiscard]] json parse(std::string_view text) const;

 protected:
  [[noreturn]] void fail(const JsonPath& path, std::string_view expected,
                         std::string_view got) const;
  [[noreturn]] void fail_message(const JsonPath& path, std::string_view message) const;
  /// Fails on the first key of `object` that is not in `allowed`.
  void check_keys(const json& object, const JsonPath& path,
                  std::initializer_list<std::string_view> allowed) const;
  /// object[key]; fails with `what` expected and "nothing (missing field)" got.
  const json& require(const json& object, const JsonPath& path, std::string_view key,
                      std::string_view what) const;
  void expect_object(const json& value, const JsonPath& path, std::string_view what) const;
  std::string string(const json& value, const JsonPath& path) const;

 private:
  std::string source_;
};

}  // namespace lpvbox::io::detail
