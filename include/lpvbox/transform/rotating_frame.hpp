#pragma once
/// @file
/// The rotating frame of the time-varying change of coordinates (issue 18): the real Jordan
/// blocks of \f$A_0\f$ and the rotation \f$R(t)\f$ that turns with each pair's frequency.

#include <Eigen/Core>

#include <vector>

namespace lpvbox {

/// One block of the real Jordan form \f$S^{-1} A_0 S\f$: a real eigenvalue (size 1) or a pair
/// \f$a \pm ib\f$, \f$b > 0\f$ (size 2, the block \f$[[a, b], [-b, a]]\f$).
struct RotatingBlock {
  Eigen::Index first = 0;  ///< index of its first coordinate
  Eigen::Index size = 1;   ///< 1 or 2
  double real_part = 0.0;  ///< a (the eigenvalue itself for size 1)
  double frequency = 0.0;  ///< b > 0 for a pair, 0 for a real eigenvalue
};

/// \f$R(t) = e^{\Omega t}\f$, block diagonal with the rotations
/// \f$\begin{bmatrix} \cos bt & \sin bt \\ -\sin bt & \cos bt \end{bmatrix}\f$ of the pairs (and
/// 1 for the real eigenvalues), where \f$\Omega\f$ holds the blocks \f$[[0, b], [-b, 0]]\f$.
/// With \f$S^{-1} A_0 S = D + \Omega + E_0\f$ (\f$D\f$ the diagonal of real parts, \f$E_0\f$ the
/// rounding residue), \f$w = R(t)^T z\f$ turns \f$\dot z = (D + \Omega) z + r\f$ into
/// \f$\dot w = D w + R(t)^T r\f$: \f$D\f$ commutes with \f$R(t)\f$, and \f$\dot R = \Omega R\f$.
/// The frequencies are the doubles stored here, taken as exact: \f$R(t)\f$ is the exact
/// rotation by \f$b t\f$ for these b.
class RotatingFrame {
 public:
  RotatingFrame() = default;
  /// @pre the blocks tile 0..dimension-1 in order, sizes 1 or 2, frequency > 0 exactly for size 2.
  RotatingFrame(Eigen::Index dimension, std::vector<RotatingBlock> blocks);

  Eigen::Index dimension() const { return dimension_; }
  const std::vector<RotatingBlock>& blocks() const { return blocks_; }
  bool empty() const { return blocks_.empty(); }
  /// Largest real part: the abscissa of the rotating predictor's linear part D.
  double abscissa() const;
  /// The frequencies b of the pairs, in block order.
  std::vector<double> frequencies() const;

  /// \f$D\f$ (diagonal of the real parts).
  Eigen::MatrixXd real_parts() const;
  /// \f$\Omega\f$.
  Eigen::MatrixXd generator() const;
  /// \f$P\f$: ones on the blocks of the block diagonal, so that \f$|R(t)| \le P\f$ entrywise.
  Eigen::MatrixXd block_ones() const;

  /// \f$R(t)\f$ as computed (cos and sin of the rounded angle): for Euler and for display.
  void rotation(double t, Eigen::Ref<Eigen::MatrixXd> R) const;
  /// A guaranteed enclosure over a time interval: for every real \f$t \in [t_0, t_1]\f$,
  /// \f$|R(t) - R_{mid}| \le\f$ `radius` entrywise (libm's error and the rounding of the angle
  /// included). `mid` is the rotation at the computed midpoint. No allocation.
  void enclose(double t0, double t1, Eigen::Ref<Eigen::MatrixXd> mid,
               Eigen::Ref<Eigen::MatrixXd> radius) const;
  /// The largest `radius` entry of enclose(t, t): the rounding error of R at time t (no matrix).
  double rounding_radius(double t) const;

 private:
  Eigen::Index dimension_ = 0;
  std::vector<RotatingBlock> blocks_;
};

}  // namespace lpvbox
