#include <lpvbox/certificate/certification_diagnosis.hpp>

#include "../numerics/spectral_abscissa.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <string>

namespace lpvbox {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    text += (i ? ", " : "") + number(std::abs(v(i)) < 1e-12 ? 0.0 : v(i));
  }
  return text + "]";
}

}  // namespace

double spectral_abscissa(const Eigen::MatrixXd& A) { return detail::spectral_abscissa(A); }

std::optional<Eigen::VectorXd> common_null_vector(const UncertainDynamics& dynamics,
                                                  double tolerance) {
  const auto& vertices = dynamics.vertices();
  if (vertices.empty()) return std::nullopt;
  const Eigen::Index n = dynamics.dimension();
  Eigen::MatrixXd stacked(n * static_cast<Eigen::Index>(vertices.size()), n);
  for (std::size_t i = 0; i < vertices.size(); ++i)
    stacked.middleRows(static_cast<Eigen::Index>(i) * n, n) = dynamics.A0() + vertices[i];
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double scale = std::max(1.0, sigma(0));
  if (sigma(n - 1) > tolerance * scale) return std::nullopt;
  Eigen::VectorXd v = svd.matrixV().col(n - 1);
  // Sign and scale for display: largest entry positive and equal to 1.
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  v /= v(largest);
  return v;
}

std::optional<std::string> find_obstruction(const UncertainDynamics& original,
                                            const UncertainDynamics& transformed,
                                            const MetzlerTransform& transform) {
  if (const auto v = common_null_vector(original)) {
    return "every admissible A(theta) has the eigenvalue 0 with the same eigenvector v = " +
           vector_text(*v) +
           " (A(theta) v = 0 at every vertex): the component of x along v never forgets its "
           "initial value and follows the input without decay, so no predictor can be "
           "input-to-state stable (for example absolute positions; predict relative "
           "coordinates instead)";
  }
  const double a0_abscissa = spectral_abscissa(original.A0());
  if (a0_abscissa >= 0.0) {
    return "A0 is not Hurwitz: its eigenvalues reach real part " + number(a0_abscissa) +
           " >= 0, so even the centre dynamics do not decay and the predictor cannot be "
           "input-to-state stable";
  }
  // On boxes [-z, z] the predictor reduces to dz/dt = (M + N + dA+ + dA-) z.
  const Eigen::MatrixXd symmetric_mode = transform.metzler_part + transform.remainder +
                                         transformed.delta_plus() + transformed.delta_minus();
  const double symmetric_abscissa = spectral_abscissa(symmetric_mode);
  if (symmetric_abscissa >= 0.0) {
    const std::string matrix = transform.is_metzler() ? "A0 + dA+ + dA-" : "M + N + dA+ + dA-";
    return "the predictor's symmetric mode is unstable: on boxes [-z, z] it is dz/dt = (" + matrix +
           ") z (in the " + std::string(to_string(transform.method)) +
           " coordinates), and that Metzler matrix has an eigenvalue with real part " +
           number(symmetric_abscissa) +
           " >= 0, so the bounds of the predictor do not decay although A0 is Hurwitz; the "
           "uncertainty (dA+, dA-) is too large for this centre";
  }
  return std::nullopt;
}

}  // namespace lpvbox
