#pragma once
/// @file
/// The JSON of `lpvbox certify` (spec/cli.md).
#include <lpvbox/certificate/theorem1_certificate.hpp>

#include <string>

namespace lpvbox {

/// `{"feasible", "solver", "margin", "certificate": {the ten diagonals}, "check":
/// {"max_eig_upsilon", "min_positivity"}}` when feasible; when not, `feasible`, `solver`,
/// `margin` (null when the solver reached no solution), `check` when a candidate was re-checked,
/// and `diagnosis`. One line, newline-terminated; non-finite numbers are written as null.
std::string certification_to_json(const CertificationResult& result);

}  // namespace lpvbox
