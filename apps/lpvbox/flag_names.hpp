#pragma once
// The library's messages name its options' fields (PredictionOptions::split); the command line
// reports them with the flags its users type (--split).

#include <string>
#include <string_view>

namespace lpvbox::cli {

/// `message` with each library option that has a flag replaced by the flag.
std::string with_flag_names(std::string_view message);

}  // namespace lpvbox::cli
