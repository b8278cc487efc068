#include <lpvbox/certificate/theorem1_lmi.hpp>
#include <lpvbox/errors.hpp>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace lpvbox {

Eigen::VectorXd& Theorem1Certificate::diagonal(std::size_t k) {
  return const_cast<Eigen::VectorXd&>(std::as_const(*this).diagonal(k));
}

const Eigen::VectorXd& Theorem1Certificate::diagonal(std::size_t k) const {
  switch (k) {
    case 0:
      return P;
    case 1:
      return Q;
    case 2:
      return Q_plus;
    case 3:
      return Q_minus;
    case 4:
      return Z_plus;
    case 5:
      return Z_minus;
    case 6:
      return Psi_plus;
    case 7:
      return Psi_minus;
    case 8:
      return Psi;
    case 9:
      return Gamma;
    default:
      break;
  }
  LPVBOX_DEMAND(k < matrix_count);
  return P;  // unreachable
}

Theorem1Certificate Theorem1Certificate::zero(Eigen::Index two_n) {
  Theorem1Certificate c;
  for (std::size_t k = 0; k < matrix_count; ++k) c.diagonal(k) = Eigen::VectorXd::Zero(two_n);
  return c;
}

Theorem1Matrices theorem1_matrices(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N,
                                   const Eigen::MatrixXd& delta_plus,
                                   const Eigen::MatrixXd& delta_minus) {
  const Eigen::Index n = M.rows();
  LPVBOX_DEMAND(M.cols() == n && N.rows() == n && N.cols() == n);
  LPVBOX_DEMAND(delta_plus.rows() == n && delta_plus.cols() == n);
  LPVBOX_DEMAND(delta_minus.rows() == n && delta_minus.cols() == n);
  Theorem1Matrices m;
  m.linear.resize(2 * n, 2 * n);
  m.linear << M, -N, -N, M;
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(n, n);
  m.R_plus.resize(2 * n, 2 * n);
  m.R_plus << zero, -delta_minus, zero, delta_plus;
  m.R_minus.resize(2 * n, 2 * n);
  m.R_minus << delta_plus, zero, -delta_minus, zero;
  return m;
}

Eigen::MatrixXd upsilon(const Theorem1Matrices& matrices, const Theorem1Certificate& c) {
  const Eigen::Index m = matrices.two_n();
  for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k)
    LPVBOX_DEMAND(c.diagonal(k).size() == m);
  const Eigen::MatrixXd& A = matrices.linear;
  const Eigen::MatrixXd& Rp = matrices.R_plus;
  const Eigen::MatrixXd& Rm = matrices.R_minus;
  const auto D = [](const Eigen::VectorXd& v) { return v.asDiagonal(); };

  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(4 * m, 4 * m);
  const auto block = [&](Eigen::Index i, Eigen::Index j) { return U.block(i * m, j * m, m, m); };
  Eigen::MatrixXd u11 = A.transpose() * D(c.P) + D(c.P) * A;
  u11.diagonal() += c.Q;
  Eigen::MatrixXd u12 = A.transpose() * D(c.Z_plus) + D(c.P) * Rp;
  u12.diagonal() += c.Psi_plus;
  Eigen::MatrixXd u13 = A.transpose() * D(c.Z_minus) + D(c.P) * Rm;
  u13.diagonal() += c.Psi_minus;
  Eigen::MatrixXd u22 = D(c.Z_plus) * Rp + Rp.transpose() * D(c.Z_plus);
  u22.diagonal() += c.Q_plus;
  Eigen::MatrixXd u23 = D(c.Z_plus) * Rm + Rp.transpose() * D(c.Z_minus);
  u23.diagonal() += c.Psi;
  Eigen::MatrixXd u33 = D(c.Z_minus) * Rm + Rm.transpose() * D(c.Z_minus);
  u33.diagonal() += c.Q_minus;

  block(0, 0) = u11;
  block(0, 1) = u12;
  block(1, 0) = u12.transpose();
  block(0, 2) = u13;
  block(2, 0) = u13.transpose();
  block(1, 1) = u22;
  block(1, 2) = u23;
  block(2, 1) = u23.transpose();
  block(2, 2) = u33;
  block(0, 3).diagonal() = c.P;
  block(3, 0).diagonal() = c.P;
  block(1, 3).diagonal() = c.Z_plus;
  block(3, 1).diagonal() = c.Z_plus;
  block(2, 3).diagonal() = c.Z_minus;
  block(3, 2).diagonal() = c.Z_minus;
  block(3, 3).diagonal() = -c.Gamma;
  return U;
}

Eigen::VectorXd strict_rows(const Theorem1Certificate& c) {
  const Eigen::Index m = c.P.size();
  Eigen::VectorXd rows(7 * m);
  rows.segment(0 * m, m) = c.P + c.Z_plus;
  rows.segment(1 * m, m) = c.P + c.Z_minus;
  rows.segment(2 * m, m) = c.Gamma;
  // Q + min(Q+, Q-) + 2 min(Psi+, Psi-) > 0 holds iff all four combinations are > 0.
  rows.segment(3 * m, m) = c.Q + c.Q_plus + 2.0 * c.Psi_plus;
  rows.segment(4 * m, m) = c.Q + c.Q_plus + 2.0 * c.Psi_minus;
  rows.segment(5 * m, m) = c.Q + c.Q_minus + 2.0 * c.Psi_plus;
  rows.segment(6 * m, m) = c.Q + c.Q_minus + 2.0 * c.Psi_minus;
  return rows;
}

bool CertificateCheck::passes() const {
  return std::isfinite(max_eig_upsilon) && std::isfinite(min_positivity) &&
         max_eig_upsilon <= -rounding_bound && min_positivity > 0.0;
}

CertificateCheck check_certificate(const Theorem1Matrices& matrices, const Theorem1Certificate& c) {
  CertificateCheck check;
  check.max_eig_upsilon = std::numeric_limits<double>::infinity();
  check.min_positivity = -std::numeric_limits<double>::infinity();
  const Eigen::Index m = matrices.two_n();
  for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k) {
    const Eigen::VectorXd& d = c.diagonal(k);
    if (d.size() != m || !d.allFinite()) return check;  // fails
  }
  const Eigen::MatrixXd U = upsilon(matrices, c);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(U, Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) return check;
  check.max_eig_upsilon = eigen.eigenvalues().maxCoeff();
  check.rounding_bound = 100.0 * std::numeric_limits<double>::epsilon() * U.norm();
  check.min_positivity = strict_rows(c).minCoeff();
  return check;
}

namespace {

/// J: swaps the lower and upper halves of a 2n-vector.
Eigen::VectorXd swapped(const Eigen::VectorXd& v) {
  const Eigen::Index n = v.size() / 2;
  Eigen::VectorXd w(v.size());
  w << v.tail(n), v.head(n);
  return w;
}

/// The symmetric certificate whose free variable `r` (layout of Theorem1Sdp) is 1, others 0.
void set_reduced_variable(Theorem1Certificate& c, Eigen::Index r, double value) {
  const Eigen::Index m = c.P.size(), n = m / 2;
  const auto half = [&](Eigen::VectorXd& d, Eigen::Index i) {  // entries i and i + n
    d(i) = value;
    d(i + n) = value;
  };
  const auto mirror_pair = [&](Eigen::VectorXd& plus, Eigen::VectorXd& minus, Eigen::Index j) {
    plus(j) = value;
    minus((j + n) % m) = value;
  };
  if (r < n) return half(c.P, r);
  r -= n;
  if (r < n) return half(c.Q, r);
  r -= n;
  if (r < m) return mirror_pair(c.Q_plus, c.Q_minus, r);
  r -= m;
  if (r < m) return mirror_pair(c.Z_plus, c.Z_minus, r);
  r -= m;
  if (r < m) return mirror_pair(c.Psi_plus, c.Psi_minus, r);
  r -= m;
  if (r < n) return half(c.Psi, r);
  r -= n;
  LPVBOX_DEMAND(r < n);
  half(c.Gamma, r);
}

/// V_+ and V_- (4m x 2m): columns e_a + e_b and e_a - e_b over the orbits {a, b} of T, where
/// xi = [X; X+; Y; delta] (Y = -X-) maps to [-JX; -JY; -JX+; -J delta].
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> symmetry_bases(Eigen::Index m) {
  const Eigen::Index n = m / 2;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> orbits;
  for (Eigen::Index i = 0; i < n; ++i) orbits.push_back({i, i + n});                    // X
  for (Eigen::Index j = 0; j < m; ++j) orbits.push_back({m + j, 2 * m + (j + n) % m});  // X+, Y
  for (Eigen::Index i = 0; i < n; ++i) orbits.push_back({3 * m + i, 3 * m + i + n});    // delta
  Eigen::MatrixXd plus = Eigen::MatrixXd::Zero(4 * m, 2 * m);
  Eigen::MatrixXd minus = Eigen::MatrixXd::Zero(4 * m, 2 * m);
  for (std::size_t k = 0; k < orbits.size(); ++k) {
    const Eigen::Index col = static_cast<Eigen::Index>(k);
    plus(orbits[k].first, col) = 1.0;
    plus(orbits[k].second, col) = 1.0;
    minus(orbits[k].first, col) = 1.0;
    minus(orbits[k].second, col) = -1.0;
  }
  return {plus, minus};
}

}  // namespace

Theorem1Certificate mirrored(const Theorem1Certificate& c) {
  Theorem1Certificate r;
  r.P = swapped(c.P);
  r.Q = swapped(c.Q);
  r.Q_plus = swapped(c.Q_minus);
  r.Q_minus = swapped(c.Q_plus);
  r.Z_plus = swapped(c.Z_minus);
  r.Z_minus = swapped(c.Z_plus);
  r.Psi_plus = swapped(c.Psi_minus);
  r.Psi_minus = swapped(c.Psi_plus);
  r.Psi = swapped(c.Psi);
  r.Gamma = swapped(c.Gamma);
  return r;
}

Theorem1Certificate Theorem1Sdp::certificate(const Eigen::VectorXd& y) const {
  LPVBOX_DEMAND(y.size() == margin_variable() + 1);
  Theorem1Certificate c = Theorem1Certificate::zero(two_n);
  for (Eigen::Index r = 0; r < margin_variable(); ++r) set_reduced_variable(c, r, y(r));
  return c;
}

Theorem1Sdp theorem1_sdp(const Theorem1Matrices& matrices) {
  const Eigen::Index m = matrices.two_n();
  LPVBOX_DEMAND(m > 0 && m % 2 == 0);
  Theorem1Sdp sdp;
  sdp.two_n = m;
  const Eigen::Index t = sdp.margin_variable();
  SdpProblem& problem = sdp.problem;
  problem.variable_count = t + 1;
  problem.objective = Eigen::VectorXd::Zero(problem.variable_count);
  problem.objective(t) = 1.0;  // maximise t

  // Blocks 1 and 2: -V'(Upsilon(y) + t I)V >= 0 for V = V+, V-. Upsilon is linear in y, so the
  // coefficient of a variable is Upsilon of the unit certificate of that variable.
  const auto [plus_basis, minus_basis] = symmetry_bases(m);
  std::array<SdpBlock, 2> lmi;
  for (SdpBlock& block : lmi) {
    block.kind = SdpBlock::Kind::dense;
    block.size = 2 * m;
    block.constant = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  }
  Theorem1Certificate unit = Theorem1Certificate::zero(m);
  const Eigen::Index strict_count = 7 * m;
  SdpBlock rows;
  rows.kind = SdpBlock::Kind::diagonal;
  rows.size = strict_count + 2 * problem.variable_count;
  rows.constant = Eigen::MatrixXd::Zero(rows.size, 1);
  for (Eigen::Index variable = 0; variable < t; ++variable) {
    set_reduced_variable(unit, variable, 1.0);
    const Eigen::MatrixXd U = upsilon(matrices, unit);
    const Eigen::VectorXd r = strict_rows(unit);
    set_reduced_variable(unit, variable, 0.0);
    for (std::size_t b = 0; b < 2; ++b) {
      const Eigen::MatrixXd& V = b == 0 ? plus_basis : minus_basis;
      const Eigen::MatrixXd projected = V.transpose() * U * V;
      for (Eigen::Index col = 0; col < 2 * m; ++col)
        for (Eigen::Index row = 0; row <= col; ++row)
          if (projected(row, col) != 0.0)
            lmi[b].coefficients.push_back({variable, row, col, -projected(row, col)});
    }
    // Block 3 (scalar inequalities): strict rows - t >= 0.
    for (Eigen::Index row = 0; row < strict_count; ++row)
      if (r(row) != 0.0) rows.coefficients.push_back({variable, row, row, r(row)});
  }
  for (SdpBlock& block : lmi) {
    for (Eigen::Index i = 0; i < 2 * m; ++i) block.coefficients.push_back({t, i, i, -2.0});
    problem.blocks.push_back(std::move(block));
  }
  for (Eigen::Index row = 0; row < strict_count; ++row)
    rows.coefficients.push_back({t, row, row, -1.0});
  // Then 1 -+ y_j >= 0 for every variable (the entries of a symmetric certificate are the y_j).
  for (Eigen::Index j = 0; j < problem.variable_count; ++j) {
    const Eigen::Index upper_row = strict_count + 2 * j, lower_row = upper_row + 1;
    rows.constant(upper_row, 0) = 1.0;
    rows.coefficients.push_back({j, upper_row, upper_row, -1.0});
    rows.constant(lower_row, 0) = 1.0;
    rows.coefficients.push_back({j, lower_row, lower_row, 1.0});
  }
  problem.blocks.push_back(std::move(rows));
  return sdp;
}

}  // namespace lpvbox
