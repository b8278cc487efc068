#pragma once
/// @file
/// The polytopic interval predictor of Theorem 1, eq. (IP_main).

#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/predictor/input_term.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>
#include <lpvbox/transform/metzler_split.hpp>

#include <memory>
#include <vector>

namespace lpvbox {

struct PolytopicPredictorTestAccess;  // tests/predictor/test_polytopic_predictor.cpp
namespace detail {
struct InputMemoAccess;  // src/predictor/input_memo_access.hpp: a cache's memo (internal)
}

/// Eq. (IP_main) with the centre split \f$A_0 = M - N\f$ (\f$M\f$ Metzler, \f$N \ge 0\f$):
/// \f[ \dot{\underline{x}} = M\underline{x} - N\overline{x} + \underline{w}(\underline{x},
///     \overline{x}) + B^+\underline{d} - B^-\overline{d}, \qquad
///     \dot{\overline{x}} = M\overline{x} - N\underline{x} + \overline{w}(\underline{x},
///     \overline{x}) + B^+\overline{d} - B^-\underline{d}, \f]
/// where \f$\underline{w} \le \Delta A\, x \le \overline{w}\f$ for every admissible
/// \f$\Delta A = A(\theta) - A_0\f$ and \f$x \in [\underline{x}, \overline{x}]\f$ (Aggregation):
/// with `sum`, \f$\overline{w} = \Delta A_+\overline{x}^+ + \Delta A_-\underline{x}^-\f$ and
/// \f$\underline{w} = -\Delta A_+\underline{x}^- - \Delta A_-\overline{x}^+\f$, exactly eq.
/// (IP_main) when \f$A_0\f$ is Metzler (\f$N = 0\f$); `max` and `max_lemma1` take the
/// elementwise maximum (minimum) over the vertices instead of the sum, which is valid because
/// \f$\sum_i \lambda_i = 1\f$ and never looser. For the interval form the vertices are the
/// corners of each entry's range, which vary independently.
/// The crosswise \f$-N\overline{x}\f$ term keeps the error dynamics cooperative when \f$A_0\f$ is
/// not Metzler (see MetzlerTransform), so the predictor is sound for any \f$A_0\f$; it is stable
/// when the conditions of Theorem 1 hold for its linear part (docs/soundness.md: the tighter
/// aggregations are bounded by the `sum` predictor, by comparison).
class PolytopicPredictor final : public IntervalPredictor {
 public:
  /// `dynamics` must already be in the coordinates the predictor runs in.
  PolytopicPredictor(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                     InputBounds input, Aggregation aggregation = Aggregation::sum);

  /// The predictor of `PolytopicPredictor(UncertainDynamics::polytope(A0, vertices), B, input,
  /// aggregation)` (the same values: \f$\Delta A_\pm = \sum_i \Delta A_i^\pm\f$ summed in the
  /// same order), without building the dynamics object (its hull and copies), for callers that
  /// build many such predictors. The vertices \f$\Delta A_i\f$ must be finite (as
  /// UncertainDynamics::polytope requires) and non-empty.
  /// `Vertex` is Eigen::MatrixXd or, for 2 states, Eigen::Matrix2d (no heap matrix per vertex).
  template <typename Vertex>
  static std::unique_ptr<PolytopicPredictor> from_vertices(const Eigen::MatrixXd& A0,
                                                           const std::vector<Vertex>& vertices,
                                                           const Eigen::MatrixXd& B, InputBounds input,
                                                           Aggregation aggregation = Aggregation::sum);

  /// Becomes `*from_vertices(A0, vertices, B, input, aggregation)` in this object's storage,
  /// without its model error (widen_for_model_error): the same values, and no allocation when
  /// the sizes (states, inputs, vertices) are those of the last ones, for callers that go through
  /// many admissible sets of one size (the highway's lateral pieces).
  template <typename Vertex>
  void assign_vertices(const Eigen::MatrixXd& A0, const std::vector<Vertex>& vertices,
                       const Eigen::MatrixXd& B, const InputBounds& input,
                       Aggregation aggregation = Aggregation::sum);

  /// assign_vertices() keeping this predictor's B, input and aggregation (they have not changed).
  template <typename Vertex>
  void assign_vertices(const Eigen::MatrixXd& A0, const std::vector<Vertex>& vertices);

  Eigen::Index dimension() const override { return split_.metzler_part.rows(); }
  std::string_view equation() const override { return "IP_main"; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                  Eigen::Ref<Eigen::VectorXd> lower_rate,
                  Eigen::Ref<Eigen::VectorXd> upper_rate) const override;

  const Eigen::MatrixXd& linear_metzler() const override { return split_.metzler_part; }
  const Eigen::MatrixXd& linear_cross() const override { return split_.remainder; }
  void remainder_bounds(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& lower,
                        const Eigen::Ref<const Eigen::VectorXd>& upper,
                        Eigen::Ref<Eigen::VectorXd> remainder_lower,
                        Eigen::Ref<Eigen::VectorXd> remainder_upper) const override;

  /// Widens remainder_bounds by `state_rows`\f$_i \|x\|_\infty\f$ + `input_pad`\f$_i\f$: the
  /// error of the dynamics themselves when they were computed in floating point (a change of
  /// coordinates, docs/soundness.md). derivative() is not affected.
  /// Replaces any earlier widening; no allocation when one of the same size was set before.
  void widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                             const Eigen::Ref<const Eigen::VectorXd>& input_pad);

  const Eigen::MatrixXd& metzler_part() const { return split_.metzler_part; }
  const Eigen::MatrixXd& remainder() const { return split_.remainder; }
  Aggregation aggregation() const { return aggregation_; }

 private:
  /// remainder_bounds() on arrays, for 2 states: the same operations in the same order
  /// (internal: detail::PairStepAccess, src/integrator/pair_step.hpp).
  void remainder_bounds_2(double t0, double t1, const double* lower, const double* upper,
                          double* remainder_lower, double* remainder_upper) const override;
  /// from_vertices(): the centre split and the input; finish() does the rest.
  PolytopicPredictor(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B, InputBounds input, Aggregation aggregation);
  /// from_vertices() and assign_vertices(): \f$\Delta A_\pm\f$ summed over the vertices, then
  /// finish().
  template <typename Vertex>
  void set_vertices(const std::vector<Vertex>& vertices);
  /// Checks the parts and fills the vertex data (vertex_row_sums_, stacked_*) from
  /// delta_plus_, delta_minus_ and the vertices (used only by the max aggregations).
  template <typename Vertex>
  void finish(const std::vector<Vertex>& vertices);

  /// Writes (overwrites) the bounds \f$\underline{w}, \overline{w}\f$ of the vertex term.
  void vertex_term(const Eigen::Ref<const Eigen::VectorXd>& lower,
                   const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> w_lower,
                   Eigen::Ref<Eigen::VectorXd> w_upper) const;

  /// vertex_term()'s polytope part (the max aggregations) for n = N known when compiling
  /// (3 to 8): the same values.
  template <int N>
  void stacked_vertex_term(bool lemma1, const double* lower, const double* upper, double* w_lower,
                           double* w_upper) const;
  /// vertex_term()'s interval-form part (the max aggregations) for n = N known when compiling
  /// (3 to 8): the same values.
  template <int N>
  void entry_vertex_term(bool lemma1, const double* lower, const double* upper, double* w_lower,
                         double* w_upper) const;
  /// vertex_term() for 2 states and a polytope (the max aggregations), on raw arrays.
  inline void vertex_term_2(const double* lower, const double* upper, double* w_lower,
                            double* w_upper) const;
  /// 2 states, a polytope and a max aggregation: the vertices are kept and their term computed
  /// on fixed-size pairs (set_vertices(), vertex_term_2(), remainder_pair()).
  bool is_two_state_polytope() const {
    return !per_entry_ && aggregation_ != Aggregation::sum && split_.metzler_part.rows() == 2;
  }
  /// remainder_bounds_2() when is_two_state_polytope(): inline (src/predictor/pair_remainder.hpp),
  /// so that GuaranteedIntegrator's 2-state step runs it without a call.
  inline void remainder_pair(double t0, double t1, const double* lower, const double* upper,
                             double* remainder_lower, double* remainder_upper) const;
  friend class GuaranteedIntegrator;

  MetzlerSplit split_;
  Eigen::MatrixXd delta_plus_, delta_minus_;  // sum aggregation, and the interval form's ranges
  // Delta A_i^+ and Delta A_i^- (polytope, max aggregations), stacked: rows v n .. v n + n - 1.
  Eigen::MatrixXd stacked_plus_, stacked_minus_;
  Eigen::Index vertex_count_ = 0;
  bool per_entry_ = false;  // interval form: entries vary independently
  bool has_remainder_ = false;
  Aggregation aggregation_;
  Eigen::VectorXd vertex_row_sums_;  // bounds sum_j |Delta A_ij| over admissible Delta A, per row
  // widen_for_model_error was called (since the last assign_vertices).
  bool has_model_error_ = false;
  Eigen::VectorXd model_error_rows_, model_error_input_;
  InputTerm input_term_;
  mutable Eigen::VectorXd scratch_lower_, scratch_upper_;  // the vertex term's bounds
  mutable Eigen::VectorXd vertex_lower_, vertex_upper_;    // every vertex's, inside vertex_term
  // stacked_vertex_term and entry_vertex_term for 3 to 8 states (tests compare them with the
  // loops for any n).
  bool known_size_terms_ = true;
  friend struct PolytopicPredictorTestAccess;
  friend struct detail::InputMemoAccess;
};

}  // namespace lpvbox
