#pragma once
/// @file
/// Built-in example systems.

#include <lpvbox/model/lpv_system.hpp>

namespace lpvbox::examples {

/// The paper's motivating example: \f$\dot x = -\theta(t) x + d(t)\f$, \f$\theta \in [0.5, 1.5]\f$,
/// \f$d \in [-0.1, 0.1]\f$, \f$x(0) \in [1.0, 1.1]\f$, as the polytope \f$A_0 = -1.5\f$ with
/// vertices \f$\Delta A \in \{0, 1\}\f$ (so \f$\Delta A_+ = 1\f$, \f$\Delta A_- = 0\f$).
LpvSystem motivating_example();

}  // namespace lpvbox::examples
