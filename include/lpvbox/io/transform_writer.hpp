#pragma once
/// @file
/// Output of `lpvbox transform` (spec/cli.md).

#include <lpvbox/transform/metzler_transform.hpp>

#include <string>
#include <vector>

namespace lpvbox::io {

/// {"method", "metzler", "S", "S_inverse", "A0" (transformed), "condition_number",
///  "metzler_part", "remainder", "symmetric_mode_abscissa", "rationale"}, and
/// "intersected_with" (the methods of the further bases that `predict` intersects with this
/// one by default, issue 23) when `intersected_with` is not empty.
std::string transform_to_json(const MetzlerTransform& transform,
                              const std::vector<TransformMethod>& intersected_with = {});

}  // namespace lpvbox::io
