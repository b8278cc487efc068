#pragma once
// Internal to the library: what a predictor computes for a step from the step's times and its
// model alone, kept across the predictions of one PredictionCache (docs/architecture.md,
// "Step memos"). Not installed.

#include <Eigen/Core>

#include <vector>

namespace lpvbox::detail {

/// Records of `width` numbers, one per step of a grid t_k = k dt, each tagged with the exact
/// interval [t0, t1] it was computed for, and valid for one model, named by its `signature`
/// (every number the records depend on, compared bit for bit). A record is found only for the
/// interval it was stored for, so a caller whose calls differ from one prediction to the next
/// (a subdivided step, a substep) computes those calls itself and gets the same values.
class StepMemo {
 public:
  /// Records at most this many numbers in all (32 MiB): steps beyond it are not kept.
  static constexpr Eigen::Index max_numbers = Eigen::Index{1} << 22;

  /// Readies the memo for a run of `steps` grid steps of `dt` with records of `width` numbers
  /// for the model `signature`. The records stay when all of these are what they were;
  /// otherwise the memo starts afresh.
  void bind(const std::vector<double>& signature, double dt, Eigen::Index steps,
            Eigen::Index width);

  /// The record stored for exactly [t0, t1], or null.
  const double* find(double t0, double t1) const {
    const Eigen::Index k = index(t0);
    if (k < 0 || t0s_[static_cast<std::size_t>(k)] != t0 || t1s_[static_cast<std::size_t>(k)] != t1)
      return nullptr;
    return numbers_.data() + k * width_;
  }

  /// Where to store the record of [t0, t1] (found afterwards by find(t0, t1)), or null when
  /// its step is beyond the grid or the memo's size, or holds another interval's record. The
  /// caller writes all `width` numbers before its next call.
  double* slot_for(double t0, double t1);

 private:
  friend struct StepMemoTestAccess;  // tests/support/step_memo_access.hpp

  /// The step whose record [t0, t1] would be (t0 within rounding of t_k), or -1.
  Eigen::Index index(double t0) const {
    if (!(dt_ > 0.0) || !(t0 >= -0.5 * dt_)) return -1;
    const double k = t0 / dt_ + 0.5;
    if (!(k < static_cast<double>(capacity_))) return -1;
    return static_cast<Eigen::Index>(k);
  }

  std::vector<double> signature_;
  double dt_ = 0.0;
  Eigen::Index width_ = 0, capacity_ = 0;
  std::vector<double> t0s_, t1s_;  // NaN: no record
  std::vector<double> numbers_;
};

/// The memos of one basis's run, kept by a PredictionCache per basis slot: in rotating
/// coordinates (src/rotating_run.hpp) its predictor's prepared steps and the enclosures of
/// R(t_k); in static ones its input term's enclosures of a time-varying input.
struct RunMemos {
  StepMemo prepared, points, input;
};

}  // namespace lpvbox::detail
