#pragma once
/// @file
/// Output of `lpvbox transform` (spec/cli.md).

#include <lpvbox/transform/metzler_transform.hpp>

#include <string>

namespace lpvbox::io {

/// {"method", "metzler", "S", "S_inverse", "A0" (transformed), "condition_number",
///  "metzler_part", "remainder", "symmetric_mode_abscissa", "rationale"}.
std::string transform_to_json(const MetzlerTransform& transform);

}  // namespace lpvbox::io
