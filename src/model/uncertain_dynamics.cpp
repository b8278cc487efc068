#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include "affine_vertices.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

std::string shape(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void require_square_finite(const Eigen::MatrixXd& M, Eigen::Index n, const std::string& what) {
  if (M.rows() != n || M.cols() != n) {
    throw InputError(what + ": expected a " + std::to_string(n) + "x" + std::to_string(n) +
                     " matrix, got " + shape(M));
  }
  if (!M.allFinite()) throw InputError(what + ": expected finite numbers, got NaN or infinity");
}

}  // namespace

UncertainDynamics UncertainDynamics::polytope(Eigen::MatrixXd A0,
                                              std::vector<Eigen::MatrixXd> vertices) {
  if (A0.rows() == 0 || A0.rows() != A0.cols()) {
    throw InputError("A0: expected a non-empty square matrix, got " + shape(A0));
  }
  require_square_finite(A0, A0.rows(), "A0");
  if (vertices.empty()) throw InputError("vertices: expected at least one vertex, got none");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    require_square_finite(vertices[i], A0.rows(), "vertices[" + std::to_string(i) + "]");
  }
  UncertainDynamics d;
  d.form_ = DynamicsForm::polytope;
  d.A0_ = std::move(A0);
  d.vertices_ = std::move(vertices);
  d.finish_polytope();
  return d;
}

void UncertainDynamics::finish_polytope() {
  const Eigen::Index n = A0_.rows();
  delta_plus_ = Eigen::MatrixXd::Zero(n, n);
  delta_minus_ = Eigen::MatrixXd::Zero(n, n);
  hull_.lower = A0_ + vertices_.front();
  hull_.upper = hull_.lower;
  for (const auto& vertex : vertices_) {
    // Theorem 1: Delta A_+ = sum_i Delta A_i^+, Delta A_- = sum_i Delta A_i^-.
    delta_plus_ += positive_part(vertex);
    delta_minus_ += negative_part(vertex);
    hull_.lower = hull_.lower.cwiseMin(A0_ + vertex);
    hull_.upper = hull_.upper.cwiseMax(A0_ + vertex);
  }
}

UncertainDynamics UncertainDynamics::affine(const Eigen::MatrixXd& A,
                                            const std::vector<AffineTerm>& terms,
                                            const Eigen::MatrixXd& A0) {
  if (A.rows() == 0 || A.rows() != A.cols()) {
    throw InputError("affine.A: expected a non-empty square matrix, got " + shape(A));
  }
  const Eigen::Index n = A.rows();
  require_square_finite(A, n, "affine.A");
  constexpr std::size_t max_terms = 20;  // 2^20 corners is already a million vertices
  if (terms.size() > max_terms) {
    throw InputError("affine.terms: expected at most " + std::to_string(max_terms) +
                     " parameters (the polytope has 2^p vertices), got " +
                     std::to_string(terms.size()));
  }
  for (std::size_t j = 0; j < terms.size(); ++j) {
    const auto& term = terms[j];
    const std::string where = "affine.terms[" + std::to_string(j) + "]";
    require_square_finite(term.matrix, n, where + ".matrix");
    if (!std::isfinite(term.range_lower) || !std::isfinite(term.range_upper) ||
        term.range_lower > term.range_upper) {
      throw InputError(where + ".range: expected finite lo <= hi, got [" +
                       std::to_string(term.range_lower) + ", " + std::to_string(term.range_upper) +
                       "]");
    }
  }
  const auto lower = [&](std::size_t j) { return terms[j].range_lower; };
  const auto upper = [&](std::size_t j) { return terms[j].range_upper; };
  const auto matrix = [&](std::size_t j) -> const Eigen::MatrixXd& { return terms[j].matrix; };
  Eigen::MatrixXd centre = A0.size() == 0 ? detail::affine_mean(A, terms.size(), lower, upper, matrix) : A0;
  require_square_finite(centre, n, "A0");

  const std::size_t corners = std::size_t{1} << terms.size();
  constexpr double max_entries = 1 << 24;  // 128 MiB of vertex matrices
  if (static_cast<double>(corners) * static_cast<double>(n * n) > max_entries) {
    throw InputError("affine.terms: expected at most " + std::to_string(max_entries) +
                     " vertex entries (2^p corners of n x n matrices), got 2^" +
                     std::to_string(terms.size()) + " x " + std::to_string(n * n));
  }
  std::vector<Eigen::MatrixXd> vertices;
  detail::affine_vertices(A, centre, terms.size(), lower, upper, matrix, vertices);
  UncertainDynamics d = polytope(std::move(centre), std::move(vertices));
  d.form_ = DynamicsForm::affine;
  return d;
}

UncertainDynamics UncertainDynamics::interval(Eigen::MatrixXd lower, Eigen::MatrixXd upper,
                                              Eigen::MatrixXd A0) {
  if (lower.rows() == 0 || lower.rows() != lower.cols()) {
    throw InputError("lower: expected a non-empty square matrix, got " + shape(lower));
  }
  const Eigen::Index n = lower.rows();
  require_square_finite(lower, n, "lower");
  require_square_finite(upper, n, "upper");
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (lower(i, j) > upper(i, j)) {
        throw InputError("lower[" + std::to_string(i) + "][" + std::to_string(j) +
                         "]: expected lower <= upper, got " + std::to_string(lower(i, j)) + " > " +
                         std::to_string(upper(i, j)));
      }
  if (A0.size() == 0) {
    // The Metzler matrix of the box nearest its lower corner (spec/model-format.md).
    A0 = lower;
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i)
        if (i != j && A0(i, j) < 0.0) A0(i, j) = std::min(0.0, upper(i, j));
  }
  require_square_finite(A0, n, "A0");
  UncertainDynamics d;
  d.form_ = DynamicsForm::interval;
  d.hull_ = {std::move(lower), std::move(upper)};
  if (!d.hull_.contains(A0)) {
    throw InputError("A0: expected a matrix inside [lower, upper], got one outside the box");
  }
  d.A0_ = std::move(A0);
  d.delta_plus_ = d.hull_.upper - d.A0_;
  d.delta_minus_ = d.A0_ - d.hull_.lower;
  return d;
}

UncertainDynamics UncertainDynamics::similarity(const Eigen::MatrixXd& S,
                                                const Eigen::MatrixXd& S_inverse) const {
  LPVBOX_DEMAND(S.rows() == dimension() && S.cols() == dimension());
  LPVBOX_DEMAND(S_inverse.rows() == dimension() && S_inverse.cols() == dimension());
  UncertainDynamics d;
  d.form_ = form_;
  d.A0_ = S_inverse * A0_ * S;
  if (form_ == DynamicsForm::interval) {
    // S^-1 [A0 - Delta A_-, A0 + Delta A_+] S, enclosed by Lemma 1 around the exact new centre.
    const IntervalMatrix delta{-delta_minus_, delta_plus_};
    const IntervalMatrix moved = similarity_enclosure(S_inverse, delta, S);
    d.delta_plus_ = moved.upper.cwiseMax(0.0);
    d.delta_minus_ = (-moved.lower).cwiseMax(0.0);
    d.hull_ = {d.A0_ - d.delta_minus_, d.A0_ + d.delta_plus_};
    return d;
  }
  d.vertices_.reserve(vertices_.size());
  for (const auto& vertex : vertices_) d.vertices_.push_back(S_inverse * vertex * S);
  d.finish_polytope();
  return d;
}

}  // namespace lpvbox
