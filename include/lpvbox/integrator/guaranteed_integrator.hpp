#pragma once
/// @file
/// Sound time integration of an interval predictor: the bounds hold for the continuous-time
/// system at the grid times and on the whole of every step, rounding included.

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/integrator/metzler_exponential.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lpvbox {

class PolytopicPredictor;

namespace detail {
struct PairStepAccess;  // src/integrator/pair_step.hpp: the 2-state steps (internal)
}  // namespace detail

/// One step of the predictor in its cooperative form \f$\dot{y} = J y + \varphi(t, y)\f$,
/// \f$y = (\underline{x}, -\overline{x})\f$ (IntervalPredictor, docs/soundness.md).
///
/// With \f$\Phi(h) = \int_0^h e^{J\tau} d\tau \ge 0\f$ (J is Metzler) and \f$\underline{Y}\f$ a
/// lower bound of \f$y\f$ on the step (the tube),
/// \f[ y(t_k + h) \ge y_k + \Phi(h)\,\bigl(J y_k + \underline{\varphi}\bigr), \qquad
///     \underline{\varphi} \le \varphi(s, \underline{Y}),\ s \in [t_k, t_k + h], \f]
/// because \f$e^{Jh} = I + \Phi(h) J\f$ and \f$\varphi\f$ is nondecreasing. The tube is proven by
/// a first-exit argument: a candidate \f$\underline{Y}\f$ is accepted when
/// \f$y_k - \Phi(h)\,(J y_k + \underline{\varphi}(\underline{Y}))^- > \underline{Y}\f$.
/// \f$\Phi\f$ is enclosed rigorously once per step length (MetzlerExponential) and every product
/// is pushed outward by a bound on its rounding error. A step whose tube cannot be proven is
/// split in halves (up to 2^12 pieces). Converges to the continuous-time predictor as dt -> 0
/// (first order).
///
/// \f$\Phi\f$ depends only on the linear part (M, N) and the step length, so the enclosures
/// are kept, keyed by the exact bits of M, N and h, across predictors and reset(), and shared by
/// every integrator of the process (thread-safe; bounded at a few thousand entries): a linear
/// part seen before (the highway predictor's models, whose linear parts mostly depend on the
/// options alone) is enclosed once. The results are those of a fresh integrator.
class GuaranteedIntegrator final : public Integrator {
 public:
  explicit GuaranteedIntegrator(Eigen::Index dimension);
  GuaranteedIntegrator(const GuaranteedIntegrator&) = delete;  // current_ points into itself
  GuaranteedIntegrator& operator=(const GuaranteedIntegrator&) = delete;
  std::string_view name() const override { return "guaranteed"; }
  /// Forgets the predictor and the last tube: the next step looks Phi up again from the
  /// predictor's M, N and dt (a predictor at the same address may have other dynamics), and
  /// its first tube guess starts from the step's own box, as in a fresh integrator.
  void reset() override;
  void step(const IntervalPredictor& predictor, double t, double dt,
            Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) override;
  bool encloses_steps() const override { return true; }
  void step_enclosed(const IntervalPredictor& predictor, double t, double dt,
                     Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper,
                     Eigen::Ref<Eigen::VectorXd> tube_lower,
                     Eigen::Ref<Eigen::VectorXd> tube_upper) override;

 private:
  friend struct detail::PairStepAccess;
  /// step_enclosed() of a 2-state predictor on arrays of 2 values (the highway models' runs):
  /// the same values, without the dynamic views and their size checks. Internal: through
  /// detail::PairStepAccess (src/integrator/pair_step.hpp).
  void step_enclosed_2(const IntervalPredictor& predictor, double t, double dt, double* lower,
                       double* upper, double* tube_lower, double* tube_upper);
  /// step_enclosed_2() of a PolytopicPredictor: its remainder runs inside the step, without a
  /// virtual call (the same values).
  void step_enclosed_2(const PolytopicPredictor& predictor, double t, double dt, double* lower,
                       double* upper, double* tube_lower, double* tube_upper);

  /// \f$\Phi(h)\f$'s enclosure for one (M, N, h), as the integrator uses it (immutable: shared
  /// by the integrators of the process).
  struct Phi {
    Eigen::MatrixXd diagonal;     ///< upper bound of the diagonal blocks of Phi (n x n)
    Eigen::MatrixXd cross;        ///< upper bound of the off-diagonal blocks (empty when N = 0)
    Eigen::VectorXd rows;         ///< row sums of diagonal + cross
    Eigen::VectorXd radius_rows;  ///< row sums of the enclosure's width (upper - lower)
  };
  /// One step length h = dt / 2^j.
  struct Level {
    double h = 0.0;
    std::shared_ptr<const Phi> phi;
    Eigen::VectorXd tube_lower, tube_upper;  // scratch for the halves of a split step
  };

  /// The enclosures of Phi for one linear part and dt: levels[j] for the step dt / 2^j.
  struct LevelSet {
    Eigen::MatrixXd M, N;
    double dt = 0.0;
    bool has_cross = false;       // N != 0
    Eigen::VectorXd linear_rows;  // row sums of |M| + N
    std::vector<Level> levels;
  };

  void bind(const IntervalPredictor& predictor, double dt);
  const Level& level(int depth);
  // The stepping core works on the n values behind raw pointers (step_enclosed checks the sizes).
  bool try_step(const IntervalPredictor& predictor, const Level& level, double t0, double* lower,
                double* upper, double* tube_lower, double* tube_upper);
  bool try_step_general(const IntervalPredictor& predictor, const Level& level, double t0,
                        double* lower, double* upper, double* tube_lower, double* tube_upper);
  /// try_step_general for N = n known when compiling (2 to 8; the highway models are 2-state):
  /// component i in lane i of fixed-size arrays (SSE2 pairs), each lane doing the general
  /// step's operations in its order, with the remainder bounds of a guess from
  /// `remainder(t0, t1, guess_lower, guess_upper, remainder_lower, remainder_upper)`.
  template <int N, typename Remainder>
  bool try_lanes_step(const Level& level, double t0, double* lower, double* upper,
                      double* tube_lower, double* tube_upper, const Remainder& remainder);
  /// The step_enclosed_2() entry points: advance() at depth 0 with its first try on pairs.
  template <typename Remainder>
  void enter_pair_step(const IntervalPredictor& predictor, double t, double dt, double* lower,
                       double* upper, double* tube_lower, double* tube_upper,
                       const Remainder& remainder);
  void advance(const IntervalPredictor& predictor, double t0, int depth, double* lower,
               double* upper, double* tube_lower, double* tube_upper);
  /// The step at `depth` whose try failed, in two halves at depth + 1.
  void split(const IntervalPredictor& predictor, double t0, int depth, double* lower, double* upper,
             double* tube_lower, double* tube_upper);

  static constexpr int max_depth = 12;
  static constexpr std::size_t max_level_sets = 64;  // kept linear parts (then started afresh)

  Eigen::Index n_;
  const IntervalPredictor* predictor_ = nullptr;  // current_ is the set of this predictor and dt
  double dt_ = 0.0;
  bool has_cross_ = false;
  Eigen::VectorXd linear_rows_;  // row sums of |M| + N
  std::vector<LevelSet> level_sets_;  // every linear part and dt seen, Phi built on first use
  LevelSet* current_ = nullptr;       // the set of predictor_ and dt_
  // Scratch, sized n.
  Eigen::VectorXd linear_lower_, linear_upper_, remainder_lower_, remainder_upper_;
  Eigen::VectorXd rate_lower_, rate_upper_, guess_lower_, guess_upper_, fall_, rise_;
  Eigen::VectorXd next_lower_, next_upper_, enclosure_lower_, enclosure_upper_;
  Eigen::VectorXd previous_fall_, previous_rise_;  // how far the last tube reached past its start
  bool have_previous_ = false;
  Eigen::VectorXd tube_lower_, tube_upper_;  // for step() without a tube
  // The steps on fixed-size arrays for 2 to 8 states (tests compare them with the general step).
  bool known_size_steps_ = true;
  friend struct GuaranteedIntegratorTestAccess;
};

}  // namespace lpvbox
