#pragma once
/// @file
/// Messages for the features this version does not have, shared by the command line and the
/// Python bindings so that both say the same thing (spec/cli.md: exit 2, bad usage).

#include <string_view>

namespace lpvbox::messages {

/// `--method subdivision` / `method="subdivision"`.
inline constexpr std::string_view subdivision_unavailable =
    "--method: subdivision is not available in this version of lpvbox; use --method novel (or "
    "naive, the baseline)";

/// `--integrator guaranteed` / `integrator="guaranteed"`.
inline constexpr std::string_view guaranteed_integrator_unavailable =
    "--integrator: guaranteed integration is not available in this version of lpvbox; use "
    "--integrator euler, keeping in mind that it ignores the discretisation error (its bounds can "
    "miss a true trajectory)";

}  // namespace lpvbox::messages
