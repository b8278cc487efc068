#pragma once
/// @file
/// Why Theorem 1 gives no certificate, in plain words.
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>

namespace lpvbox {

/// A cause that makes a certificate impossible, found without the SDP (each is a necessary
/// condition for input-to-state stability of the predictor), checked in this order:
/// 1. a zero eigenvalue common to every vertex: a vector v with \f$(A_0 + \Delta A_i) v = 0\f$
///    for every i, so \f$A(\theta) v = 0\f$ for every \f$\theta\f$ (the vehicle model, where
///    absolute positions never forget their initial value: \f$v = [1, 1, 0, 0]\f$);
/// 2. A0 not Hurwitz;
/// 3. the predictor's symmetric mode unstable: on boxes \f$[-z, z]\f$ with \f$z \ge 0\f$ the
///    predictor is \f$\dot z = (M + N + \Delta A_+ + \Delta A_-) z\f$, a Metzler matrix (which is
///    \f$A_0 + \Delta A_+ + \Delta A_-\f$ for a Metzler centre); if it is not Hurwitz its
///    Perron eigenvector does not decay.
/// `original` is the model's dynamics, `transformed` the dynamics in the certificate's
/// coordinates, `transform` the change of coordinates. Empty when none applies.
std::optional<std::string> find_obstruction(const UncertainDynamics& original,
                                            const UncertainDynamics& transformed,
                                            const MetzlerTransform& transform);

/// A vector v with \f$\|v\| = 1\f$ and \f$(A_0 + \Delta A_i) v \approx 0\f$ for every vertex
/// (relative tolerance `tolerance` on the smallest singular value of the stacked vertices), if
/// there is one. Empty for the interval form (it has no vertices).
std::optional<Eigen::VectorXd> common_null_vector(const UncertainDynamics& dynamics,
                                                  double tolerance = 1e-9);

/// \f$\max \mathrm{Re}\,\lambda(A)\f$.
double spectral_abscissa(const Eigen::MatrixXd& A);

}  // namespace lpvbox
