#pragma once
// Internal to the library (issue 24): what predict() and certify() do when a computation on a
// valid model overflows, turns NaN or inverts a box. Not installed.
//
// A computation that may fail because of the size of the model's entries throws ScaleError (a
// NumericalError, so that a caller that does not know it still exits 3). predict() and certify()
// catch it and call rethrow_scale_error, which decides what the user can do:
//  - a smaller step that fits the step budget (ScaleError::needed_dt): NumericalError naming it;
//  - else, when the model has an extreme entry: InputError naming that field (JSON path);
//  - else: NumericalError with the thrower's own remedy.

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Core>

#include <limits>
#include <string>

namespace lpvbox::detail {

/// A numerical failure that the magnitude of the model's entries may cause.
class ScaleError : public NumericalError {
 public:
  /// `cause`: what overflowed; `remedy`: what to try when no entry is to blame; `needed_dt`: a
  /// step at which the computation would work (NaN when none is known).
  ScaleError(std::string cause, std::string remedy,
             double needed_dt = std::numeric_limits<double>::quiet_NaN());
  /// `message` already says what to try (no other remedy, no step) and is the text when the
  /// model's entries are not blamed; `cause` (the message without its remedy) when they are.
  static ScaleError with_message(std::string message, std::string cause);
  const std::string& cause() const { return cause_; }
  const std::string& remedy() const { return remedy_; }
  double needed_dt() const { return needed_dt_; }

 private:
  struct Whole {};
  ScaleError(Whole, std::string message, std::string cause);
  std::string cause_, remedy_;
  double needed_dt_;
};

/// Entries at least this large in magnitude are blamed for an overflow: products of a few of
/// them with ordinary numbers stay far below the largest double (1.8e308) otherwise.
inline constexpr double extreme_magnitude = 1e100;

/// A number of the model and its JSON path (spec/model-format.md), e.g. "dynamics.A0[1][2]".
struct ModelEntry {
  std::string field;
  double value = 0.0;
};

/// The model's entry of largest magnitude (the first one in the file's order on a tie), over the
/// dynamics, B, the input bounds and their times, x0 and the centre.
ModelEntry largest_entry(const LpvSystem& system);

/// Rethrows `error` as the InputError or NumericalError the user can act on (see the file's
/// comment). A step smaller than `dt` is suggested when `horizon` [s] needs at most 1e8 of them
/// (NaN: no step to suggest).
[[noreturn]] void rethrow_scale_error(const ScaleError& error, const LpvSystem& system, double dt,
                                      double horizon);
/// Throws a ScaleError when the initial box of the predictor is not finite (x0 - center overflows).
void require_finite(const Box& box, const std::string& what);
/// Throws a ScaleError when what a predictor is built from is not finite: the dynamics (their
/// vertices, Delta A_+-, the hull), B or the initial box; `transformed`: they are in the
/// coordinates of a change of coordinates (S^-1 A S, S^-1 B, S^-1 x0 overflow), or the model's
/// own (sums of large vertices overflow).
void require_finite_predictor_data(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                                   const Box& box, bool transformed);
/// Whether every matrix and number of `transform` is finite (neither infinity nor NaN).
bool is_finite(const MetzlerTransform& transform);
/// Throws a ScaleError when `values` has an entry that is not finite: `what` overflowed.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what,
                    const std::string& remedy);

/// The largest step at which explicit Euler on the predictor's linear part y' = J y,
/// J = [[M, N], [N, M]] in y = (lower, -upper), is stable and keeps boxes ordered (infinity when
/// the linear part sets no limit). Derivation in numerical_checks.cpp.
double euler_step_limit(const IntervalPredictor& predictor);

/// Throws the ScaleError of an explicit Euler step from t to t + dt that wrote an inverted or
/// non-finite box.
[[noreturn]] void throw_euler_failure(const IntervalPredictor& predictor, double t, double dt,
                                      bool inverted);

/// Whether lower <= upper entrywise (NaN fails).
template <typename Lower, typename Upper>
bool is_ordered(const Eigen::DenseBase<Lower>& lower, const Eigen::DenseBase<Upper>& upper) {
  return (lower.derived().array() <= upper.derived().array()).all();
}

}  // namespace lpvbox::detail
