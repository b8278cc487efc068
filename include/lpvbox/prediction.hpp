#pragma once
/// @file
/// The top-level entry point: interval prediction of an LpvSystem over a horizon.

#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lpvbox {

class Integrator;

namespace detail {
struct PredictionCacheAccess;  // src/prediction_detail.hpp: the run memos (internal)
}

/// Which predictor.
enum class Method {
  novel,        ///< Theorem 1, eq. (IP_main), after the change of coordinates of lemmas 2-3
  naive,        ///< eq. (IP_direct) on the elementwise hull, in the model's own coordinates
  subdivision,  ///< eq. (IP_direct) on sub-boxes of the parameter set and of the initial box,
                ///< hull of the results (the paper's reference [Leurent 2018]); valid only for
                ///< a parameter that is constant in time
};

/// Which time integration.
enum class IntegratorKind {
  guaranteed,  ///< sound for the continuous-time system, rounding included (docs/soundness.md)
  euler,       ///< explicit Euler (spec/cli.md); not sound for the continuous-time system
};

/// Which coordinates the novel method runs in (issue 23).
enum class Coordinates {
  /// Every basis of intersection_bases() at once: each step in each basis, the boxes mapped
  /// back to x by Lemma 1 and intersected, and each basis's box replaced by its intersection
  /// with the Lemma 1 image of that intersection before the next step (sound: every
  /// admissible x(t_k) lies in each of them). A polytope (or affine form) whose A0 is not its
  /// centroid \f$A_0 + \mathrm{mean}_i \Delta A_i\f$ also runs about it (an interval form:
  /// about its box's midpoint), in the stable bases of that centre, beside the model's chosen
  /// basis. A further basis that cannot run is left out. Guaranteed integrator only; with
  /// euler, `single`.
  intersect,
  single,  ///< the one basis of choose_metzler_transform
};

std::string_view to_string(Method method);
std::string_view to_string(IntegratorKind integrator);
std::string_view to_string(Aggregation aggregation);
std::string_view to_string(Coordinates coordinates);
/// Inverses of to_string, shared by the command line and the Python bindings.
/// @throws InputError naming `field` and the accepted values.
Method parse_method(std::string_view text, std::string_view field = "method");
IntegratorKind parse_integrator(std::string_view text, std::string_view field = "integrator");
Aggregation parse_aggregation(std::string_view text, std::string_view field = "aggregation");
Coordinates parse_coordinates(std::string_view text, std::string_view field = "coordinates");

struct PredictionOptions {
  Method method = Method::novel;
  IntegratorKind integrator = IntegratorKind::guaranteed;
  Aggregation aggregation = Aggregation::max_lemma1;
  std::optional<double> dt;       ///< step [s]; default: the system's
  std::optional<double> horizon;  ///< [s]; default: the system's
  int split = 2;                  ///< sub-boxes per uncertain dimension (subdivision)
  Coordinates coordinates = Coordinates::intersect;  ///< novel method only
  TransformOptions transform;
};

/// Row-major so that row k (the bounds at t_k) is contiguous.
using TimeSeries = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The bounds \f$\underline{x}(t_k) \le x(t_k) \le \overline{x}(t_k)\f$, \f$t_k = k\,dt\f$,
/// k = 0..K, in the model's coordinates (centre included).
struct Prediction {
  std::string name;
  std::vector<std::string> state_names;
  Method method = Method::novel;
  IntegratorKind integrator = IntegratorKind::euler;
  double dt = 0.0;
  Eigen::VectorXd t;  ///< K+1 times [s]
  TimeSeries lower;   ///< (K+1) x n
  TimeSeries upper;   ///< (K+1) x n
  /// Guaranteed integrator only: row k bounds x(t) for every t in [t_k, t_{k+1}] (K rows).
  std::optional<TimeSeries> tube_lower, tube_upper;
  Aggregation aggregation = Aggregation::sum;  ///< novel method only
  /// The change of coordinates used (novel method only); with Coordinates::intersect, the
  /// chosen one of the bases.
  std::optional<MetzlerTransform> transform;
  /// Coordinates::intersect: the methods of the further bases intersected with `transform`
  /// (empty when it ran alone): the model's own, then, with `recentred`, those of the
  /// polytope about its centroid.
  std::vector<TransformMethod> intersected_with;
  /// Coordinates::intersect: whether the set also ran about its centroid (issue 23).
  bool recentred = false;

  Eigen::Index steps() const { return t.size() - 1; }
  /// Index of the grid time nearest to `time` (clamped to the grid).
  Eigen::Index index_at(double time) const;
};

/// Number of steps K for a horizon: the smallest K with K dt >= horizon (up to 1e-9 relative).
/// @throws InputError when dt or horizon is not a positive finite number or K is too large.
Eigen::Index step_count(double horizon, double dt);

/// What many predict() calls may share, so that each is set up once: the change of coordinates
/// of each centre \f$A_0\f$ (choose_metzler_transform is a function of \f$A_0\f$ and the
/// options) and one integrator per kind and dimension, whose enclosures of \f$\Phi(h)\f$ are
/// kept per linear part and step (GuaranteedIntegrator), and what a basis's steps compute from
/// the step's times alone (in rotating coordinates the turned vertices, the input term and the
/// enclosures of \f$R(t)\f$; with several bases, a time-varying input's enclosure over each
/// step), kept for the last model run in each basis (at most 32 MiB each) and used again when
/// the next prediction's model is the same bits. Pure memoisation: a prediction made with a
/// cache equals, bit for bit, the one made without. Not thread-safe: one per thread (or per
/// object that serialises its calls). Bounded: past a few hundred centres it starts afresh.
class PredictionCache {
 public:
  PredictionCache();
  ~PredictionCache();
  PredictionCache(PredictionCache&&) noexcept;
  PredictionCache& operator=(PredictionCache&&) noexcept;

  /// choose_metzler_transform(A0, options), computed once per A0 (exact bits) and options in
  /// the process: the transforms chosen are shared by every cache (thread-safe; bounded at a few
  /// thousand entries), and this cache keeps its own.
  /// @throws as choose_metzler_transform (nothing is kept then).
  std::shared_ptr<const MetzlerTransform> metzler_transform(const Eigen::MatrixXd& A0,
                                                            const TransformOptions& options = {});
  /// intersection_bases(A0, options), kept as metzler_transform() keeps its transforms.
  std::shared_ptr<const std::vector<MetzlerTransform>> intersection_bases(
      const Eigen::MatrixXd& A0, const TransformOptions& options = {});
  /// The integrator of this kind and dimension, kept across calls (reset() it before a run);
  /// `slot` > 0 keeps further ones (a basis each, Coordinates::intersect).
  Integrator& integrator(IntegratorKind kind, Eigen::Index dimension, int slot = 0);

 private:
  friend struct detail::PredictionCacheAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Predicts interval bounds of every trajectory of `system` over the horizon.
///
/// The novel method runs eq. (IP_main) in coordinates \f$z = S^{-1}(x - x_c)\f$ chosen by
/// choose_metzler_transform: \f$A_0, \Delta A_i \to S^{-1}(\cdot)S\f$, \f$B \to S^{-1}B\f$, the
/// initial box by Lemma 1 (eq. Interval1); each output box is mapped back by Lemma 1 and shifted
/// by \f$x_c\f$. The naive method runs eq. (IP_direct) on \f$x - x_c\f$.
/// @throws InputError for bad options, NumericalError when no change of coordinates applies.
Prediction predict(const LpvSystem& system, const PredictionOptions& options = {});

/// predict(system, options) with the transforms and integrators of `cache` (the same result,
/// bit for bit; the subdivision method does not use the cache).
Prediction predict(const LpvSystem& system, const PredictionOptions& options, PredictionCache& cache);

}  // namespace lpvbox
