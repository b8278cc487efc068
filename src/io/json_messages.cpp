// The pieces of the file readers' messages (json_messages.hpp).

#include "json_messages.hpp"

#include <lpvbox/errors.hpp>

#include <algorithm>
#include <charconv>
#include <string>

namespace lpvbox::io::detail {
namespace {

bool is_identifier(std::string_view name) {
  if (name.empty() || (name.front() >= '0' && name.front() <= '9')) return false;
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

/// A JSON string literal, invalid UTF-8 replaced, cut to kMaxQuoted characters.
std::string quote(std::string_view text) {
  const bool cut = text.size() > kMaxQuoted;
  std::string quoted = json(std::string(text.substr(0, kMaxQuoted)))
                           .dump(-1, ' ', false, json::error_handler_t::replace);
  if (cut) quoted.insert(quoted.size() - 1, "...");
  return quoted;
}

JsonPath JsonPath::key(std::string_view name) const {
  // Keys that are not identifiers ("a.b", "") are bracketed so that the path stays unambiguous.
  if (!is_identifier(name)) return JsonPath{text_ + '[' + quote(name) + ']'};
  return JsonPath{text_.empty() ? std::string(name) : text_ + '.' + std::string(name)};
}

/// Shortest round-trip text of a double ("-0.1", "2", "1e+300").
std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// What a value is, for the "got ..." part of a message.
std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return quote(value.get_ref<const std::string&>());
    case json::value_t::array:
      return value.empty() ? "an empty array" : "an array of " + std::to_string(value.size()) + (value.size() == 1 ? " element" : " elements");
    case json::value_t::object:
      return value.empty() ? "an empty object" : "an object";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return format_number(value.get<double>());
    default:
      return "an unsupported value";
  }
}

std::string join(std::initializer_list<std::string_view> words, std::string_view separator) {
  std::string text;
  for (const auto word : words) {
    if (!text.empty()) text += separator;
    text += word;
  }
  return text;
}

std::string keys_of(const json& object) {
  std::string text;
  for (const auto& item : object.items()) {
    text += (text.empty() ? "" : ", ") + quote(item.key());
  }
  return text;
}

/// Printable form of a parser message (the parser may echo raw bytes of the input).
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      constexpr std::string_view digits = "0123456789abcdef";
      out += "\\x";
      out += digits[byte >> 4U];
      out += digits[byte & 0xfU];
    }
  }
  return out;
}

/// Line and column (1-based) of the byte at `offset` (one past the end counts as a column).
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  const auto line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const auto newline = before.rfind('\n');
  return {line, newline == std::string_view::npos ? offset + 1 : offset - newline};
}

/// Line and column (1-based) of the first number token `token` outside strings, or {0, 0}.
std::pair<std::size_t, std::size_t> locate_number(std::string_view text, std::string_view token) {
  std::size_t line = 1;
  std::size_t column = 1;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (text.substr(i, token.size()) == token &&
               (i == 0 ||
                std::string_view("0123456789.+-eE").find(text[i - 1]) == std::string_view::npos)) {
      return {line, column};
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {0, 0};
}

// ---------------------------------------------------------------------------------------------
// JsonReader

void JsonReader::fail(const JsonPath& path, std::string_view expected, std::string_view got) const {
  fail_message(path, "expected " + std::string(expected) + ", got " + std::string(got));
}

void JsonReader::fail_message(const JsonPath& path, std::string_view message) const {
  throw InputError(source_ + ": " + path.str() + ": " + std::string(message));
}

void JsonReader::check_keys(const json& object, const JsonPath& path,
                        std::initializer_list<std::string_view> allowed) const {
  for (const auto& item : object.items()) {
    bool known = false;
    for (const auto key : allowed) known = known || item.key() == key;
    if (!known) {
      fail_message(path.key(item.key()),
                   "unknown field (expected one of " + join(allowed, ", ") + ")");
    }
  }
}

const json& JsonReader::require(const json& object, const JsonPath& path, std::string_view key,
                            std::string_view what) const {
  const auto found = object.find(key);
  if (found == object.end()) fail(path.key(key), what, kMissing);
  return *found;
}

void JsonReader::expect_object(const json& value, const JsonPath& path, std::string_view what) const {
  if (!value.is_object()) fail(path, what, describe(value));
}

std::string JsonReader::string(const json& value, const JsonPath& path) const {
  if (!value.is_string()) fail(path, "a string", describe(value));
  return value.get<std::string>();
}

json JsonReader::parse(std::string_view text) const {
  // Duplicate keys are not an error: nlohmann keeps the last value of a repeated key silently.
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& error) {
    // what() is "[json.exception.parse_error.101] parse error at line L, column C: REASON", but
    // its column is 0 when the lexer has just ungot a newline: recount from the byte offset.
    const std::string what = error.what();
    const auto reason = what.find(": ", what.find("] "));
    const auto [line, column] = line_and_column(text, error.byte == 0 ? 0 : error.byte - 1);
    fail(JsonPath{}, "JSON",
         "parse error at line " + std::to_string(line) + ", column " + std::to_string(column) +
             ": " + printable(reason == std::string::npos ? what : what.substr(reason + 2)));
  } catch (const json::out_of_range& error) {
    // Number overflow (1e400) has no position in nlohmann's message: find the literal.
    const std::string what = error.what();
    const auto open = what.find('\'');
    const auto close = what.rfind('\'');
    if (open == std::string::npos || close <= open) fail(JsonPath{}, "JSON", printable(what));
    const std::string token = what.substr(open + 1, close - open - 1);
    const auto [line, column] = locate_number(text, token);
    fail(JsonPath{}, "JSON with finite numbers",
         "number overflow at line " + std::to_string(line) + ", column " + std::to_string(column) +
             ": " + printable(token) + " is beyond the range of a double");
  } catch (const json::exception& error) {
    fail(JsonPath{}, "JSON", printable(error.what()));
  }
}

}  // namespace lpvbox::io::detail
