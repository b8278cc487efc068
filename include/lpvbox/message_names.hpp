#pragma once
/// @file
/// The library's messages (InputError, NumericalError) name its own parameters: the option
/// struct's field, such as `PredictionOptions::split`. A front end renames them once, where it
/// reports the error, so that its users read their own spelling (`--split` on the command line,
/// `split` in Python).

#include <span>
#include <string>
#include <string_view>

namespace lpvbox {

/// One library name and what a front end calls it instead.
struct FrontEndName {
  std::string_view library;    ///< e.g. "PredictionOptions::split"
  std::string_view front_end;  ///< e.g. "--split"
};

/// `message` with every whole occurrence of a `names[i].library` replaced by its `front_end`
/// (the first that matches). Whole names only: not inside a longer identifier or qualified name
/// (`PredictionOptions::dt` is not replaced in `HighwayPredictionOptions::dt`, in
/// `PredictionOptions::dtx` nor in `PredictionOptions::dt::x`).
std::string rename_in_message(std::string_view message, std::span<const FrontEndName> names);

}  // namespace lpvbox
