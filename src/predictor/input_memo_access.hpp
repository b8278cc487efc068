#pragma once
// Internal to the library: lends a PredictionCache's memo to a predictor's input term, so that
// a time-varying input's enclosure over each step is computed once for the predictions of the
// same model (src/prediction_intersect.cpp). Not installed.

#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "../numerics/step_memo.hpp"

#include <vector>

namespace lpvbox::detail {

/// The friend of InputTerm and PolytopicPredictor that lends the memo.
struct InputMemoAccess {
  /// Lets the input term of `predictor` keep its enclosures of a run of `steps` steps of `dt`
  /// in `memo` (which must outlive it) and take them from there: an enclosure is a function of
  /// its interval, B+ and B- and the input's samples, so the memo keeps what it has only when
  /// they are the same bits. A constant input is enclosed once already: nothing is lent.
  static void lend(PolytopicPredictor& predictor, StepMemo& memo, double dt, Eigen::Index steps) {
    InputTerm& term = predictor.input_term_;
    if (term.input_.is_constant() || term.d_lower_.size() == 0) return;
    std::vector<double> signature;
    const auto put = [&signature](const auto& x) {
      signature.insert(signature.end(), x.data(), x.data() + x.size());
    };
    signature.push_back(static_cast<double>(term.B_plus_.rows()));
    signature.push_back(static_cast<double>(term.B_plus_.cols()));
    put(term.B_plus_);
    put(term.B_minus_);
    signature.push_back(static_cast<double>(term.input_.times().size()));
    put(term.input_.times());
    put(term.input_.lower_samples());
    put(term.input_.upper_samples());
    memo.bind(signature, dt, steps, 2 * term.B_plus_.rows());
    term.memo_ = &memo;
  }
};

}  // namespace lpvbox::detail
