#pragma once
// Internal to the library: what RotatingPredictor keeps of the last step it prepared, for the
// rotating run (src/prediction_rotating.cpp), which encloses R over the same step for its tube.
// Not installed.

#include <lpvbox/predictor/rotating_predictor.hpp>

namespace lpvbox::detail {

/// The friend of RotatingPredictor that reads its prepared enclosure of R.
struct RotatingStepAccess {
  /// R(t) over [t0, t1] as RotatingFrame::enclose() gives it (mid, radius), when the predictor's
  /// last prepared step is exactly [t0, t1]; null otherwise.
  static const Eigen::MatrixXd* prepared_mid(const RotatingPredictor& predictor, double t0,
                                             double t1, const Eigen::MatrixXd** radius) {
    if (predictor.prepared_t0_ != t0 || predictor.prepared_t1_ != t1) return nullptr;
    *radius = &predictor.R_radius_;
    return &predictor.R_mid_;
  }
};

}  // namespace lpvbox::detail
