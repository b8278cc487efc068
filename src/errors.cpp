#include <lpvbox/errors.hpp>
#include <lpvbox/message_names.hpp>

#include <string>

namespace lpvbox {
namespace {

bool identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

/// Whether a name may start at `i` of `text`: not inside an identifier, nor after a `::` that
/// would make it the tail of a longer qualified name.
bool name_starts_at(std::string_view text, std::size_t i) {
  if (i == 0) return true;
  if (identifier_char(text[i - 1])) return false;
  return !(i >= 2 && text.substr(i - 2, 2) == "::");
}

/// Whether a name may end at `end` of `text` (a ':' after it, as in "name: expected", is fine).
bool name_ends_at(std::string_view text, std::size_t end) {
  if (end == text.size()) return true;
  if (identifier_char(text[end])) return false;
  return text.substr(end, 2) != "::";
}

}  // namespace

std::string rename_in_message(std::string_view message, std::span<const FrontEndName> names) {
  std::string out;
  out.reserve(message.size());
  std::size_t i = 0;
  while (i < message.size()) {
    const FrontEndName* found = nullptr;
    if (name_starts_at(message, i)) {
      for (const FrontEndName& name : names) {
        if (!name.library.empty() && message.substr(i, name.library.size()) == name.library &&
            name_ends_at(message, i + name.library.size())) {
          found = &name;
          break;
        }
      }
    }
    if (found != nullptr) {
      out += found->front_end;
      i += found->library.size();
    } else {
      out += message[i];
      ++i;
    }
  }
  return out;
}

}  // namespace lpvbox

namespace lpvbox::detail {

void throw_internal_error(const char* condition, const char* file, int line) {
  throw InternalError(std::string("lpvbox internal error: ") + condition + " failed at " + file +
                      ":" + std::to_string(line) + " (please report this bug)");
}

}  // namespace lpvbox::detail
