#pragma once
/// @file
/// The three kinds of failure lpvbox distinguishes, mapped to the command line's exit codes
/// (spec/cli.md): bad user input (2), a numerical failure the user must act on (3), and a broken
/// internal invariant (a bug in lpvbox, never the user's fault).

#include <stdexcept>
#include <string>

namespace lpvbox {

/// The user's input is malformed: a file, a field or an argument. Exit code 2.
/// The message names the source (file), the field (a JSON path) and expected-versus-got.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The input is well-formed but the computation cannot proceed (for example no change of
/// coordinates makes A0 Metzler); the message gives the reason and what to try. Exit code 3.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An internal invariant does not hold: a bug in lpvbox, not in the user's input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void throw_internal_error(const char* condition, const char* file, int line);
}  // namespace detail

}  // namespace lpvbox

/// Checks an internal invariant (never user input, which gets an InputError with a message).
#define LPVBOX_DEMAND(condition)                                               \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::lpvbox::detail::throw_internal_error(#condition, __FILE__, __LINE__); \
    }                                                                          \
  } while (false)
