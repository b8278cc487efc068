#pragma once
/// @file
/// Bounds \f$\underline{d}(t) \le d(t) \le \overline{d}(t)\f$ of the input (Assumption 2).

#include <lpvbox/interval/box.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lpvbox {

namespace detail {
struct EnclosureMemo;
struct SharedEnclosures;
}  // namespace detail

/// Piecewise-linear input bounds between samples, held constant after the last sample.
/// A constant bound is a single sample at t = 0; a known input has lower == upper.
class InputBounds {
 public:
  /// d = 0 for an input of dimension m.
  static InputBounds zero(Eigen::Index m);
  /// Constant bounds.
  static InputBounds constant(Eigen::VectorXd lower, Eigen::VectorXd upper);
  /// Samples (t_k, lower_k, upper_k), t strictly increasing from t_0 = 0.
  /// @throws InputError on inconsistent sizes, lower > upper, non-finite values, bad times.
  static InputBounds piecewise_linear(std::vector<double> times, std::vector<Eigen::VectorXd> lower,
                                      std::vector<Eigen::VectorXd> upper);
  /// piecewise_linear() with the samples as the columns of m x K matrices (column k at t_k): no
  /// vector per sample.
  /// @throws InputError as piecewise_linear().
  static InputBounds piecewise_linear_columns(std::vector<double> times, Eigen::MatrixXd lower,
                                              Eigen::MatrixXd upper);

  Eigen::Index dimension() const { return samples_->lower.rows(); }
  bool is_constant() const { return samples_->times.size() == 1; }
  const std::vector<double>& times() const { return samples_->times; }
  /// The samples, m x K: column k holds the bounds at times()[k].
  const Eigen::MatrixXd& lower_samples() const { return samples_->lower; }
  const Eigen::MatrixXd& upper_samples() const { return samples_->upper; }

  /// Writes the bounds at time t into `lower`, `upper` (sized m; no allocation).
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) const;
  /// The bounds at time t.
  Box at(double t) const;
  /// Guaranteed bounds over a time interval: `lower` \f$\le \min_{t \in [t_0, t_1]}
  /// \underline{d}(t)\f$ and `upper` \f$\ge \max_{t \in [t_0, t_1]} \overline{d}(t)\f$, the
  /// rounding of the interpolation included (sized m; no allocation).
  void enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
               Eigen::Ref<Eigen::VectorXd> upper) const;

 private:
  friend struct detail::SharedEnclosures;
  /// enclose() from the samples.
  void enclose_samples(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                       Eigen::Ref<Eigen::VectorXd> upper) const;

  struct Samples {
    std::vector<double> times;
    Eigen::MatrixXd lower, upper;  // m x K, a sample per column
  };
  InputBounds() = default;
  // Immutable once built, so copies share it (systems and predictors copy their input bounds).
  std::shared_ptr<const Samples> samples_;
  // Null but inside one intersected prediction, whose bases share the last enclosure (an
  // internal copy made by detail::SharedEnclosures; src/model/shared_enclosures.hpp).
  std::shared_ptr<detail::EnclosureMemo> memo_;
};

}  // namespace lpvbox
