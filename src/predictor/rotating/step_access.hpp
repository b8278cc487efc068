#pragma once
// Internal to the library: what RotatingPredictor keeps of the steps it prepared, for the
// rotating run (src/prediction_rotating.cpp), which encloses R over the same step for its tube,
// and for a PredictionCache, which keeps the prepared steps across predictions. Not installed.

#include <lpvbox/predictor/rotating_predictor.hpp>

#include "../../numerics/step_memo.hpp"

#include <vector>

namespace lpvbox::detail {

/// Appends what defines `frame` (each block's first index, size and frequency) to a memo's
/// signature: R(t) is a function of these and of t alone.
inline void append_frame_signature(const RotatingFrame& frame, std::vector<double>& signature) {
  for (const RotatingBlock& b : frame.blocks()) {
    signature.push_back(static_cast<double>(b.first));
    signature.push_back(static_cast<double>(b.size));
    signature.push_back(b.frequency);
  }
}

/// The friend of RotatingPredictor that reads its prepared enclosure of R and lends it a memo.
struct RotatingStepAccess {
  /// R(t) over [t0, t1] as RotatingFrame::enclose() gives it (mid, radius), when the predictor's
  /// last prepared step is exactly [t0, t1]; null otherwise.
  static const Eigen::MatrixXd* prepared_mid(const RotatingPredictor& predictor, double t0,
                                             double t1, const Eigen::MatrixXd** radius) {
    if (predictor.prepared_t0_ != t0 || predictor.prepared_t1_ != t1) return nullptr;
    *radius = &predictor.R_radius_;
    return &predictor.R_mid_;
  }

  /// Lets `predictor` keep its prepared steps of a run of `steps` steps of `dt` in `memo` (which
  /// must outlive it), and take them from there: a prepared step is a function of its interval
  /// and of the numbers named here (the frame, the vertices as the turn reads them, B, the
  /// input's samples, whether the interval form's |R| is needed), so the memo keeps what it has
  /// only when they are the same bits.
  static void lend_memo(RotatingPredictor& predictor, StepMemo& memo, double dt,
                        Eigen::Index steps) {
    const RotatingPredictor& p = predictor;
    std::vector<double> signature;
    const auto put = [&signature](const auto& x) {
      signature.insert(signature.end(), x.data(), x.data() + x.size());
    };
    signature.push_back(static_cast<double>(p.dimension()));
    signature.push_back(static_cast<double>(p.B_.cols()));
    signature.push_back(static_cast<double>(p.vertex_count_));
    signature.push_back(p.radius_.size() != 0 ? 1.0 : 0.0);
    append_frame_signature(p.frame_, signature);
    put(p.turn_coefficients_);
    put(p.B_);
    const InputBounds& input = p.input_;
    signature.push_back(static_cast<double>(input.times().size()));
    put(input.times());
    put(input.lower_samples());
    put(input.upper_samples());
    memo.bind(signature, dt, steps, p.record_width());
    predictor.memo_ = &memo;
  }
};

}  // namespace lpvbox::detail
