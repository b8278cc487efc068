#pragma once
// Internal to the library: the rows of one prediction run. Not installed.

#include <lpvbox/prediction.hpp>

namespace lpvbox::detail {

/// Grid rows (steps + 1) and step tubes (steps rows) of one run, in the model's coordinates
/// (x, the centre added). Without a tube (Euler integrator) the tube rows are the hull of the two
/// grid rows (not guaranteed, as Euler itself).
struct RunRows {
  TimeSeries lower, upper;
  TimeSeries tube_lower, tube_upper;
  Method method = Method::novel;  ///< the method that ran
};

}  // namespace lpvbox::detail
