#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>

namespace lpvbox {

Box multiply(const Eigen::MatrixXd& A, const Box& x) {
  LPVBOX_DEMAND(A.cols() == x.size());
  const Eigen::MatrixXd Ap = positive_part(A);
  const Eigen::MatrixXd Am = negative_part(A);
  // eq. (Interval1)
  return {Ap * x.lower - Am * x.upper, Ap * x.upper - Am * x.lower};
}

Box multiply(const IntervalMatrix& A, const Box& x) {
  LPVBOX_DEMAND(A.lower.cols() == x.size() && A.upper.cols() == x.size());
  const Eigen::VectorXd xlp = positive_part(x.lower), xlm = negative_part(x.lower);
  const Eigen::VectorXd xup = positive_part(x.upper), xum = negative_part(x.upper);
  const Eigen::MatrixXd Alp = positive_part(A.lower), Alm = negative_part(A.lower);
  const Eigen::MatrixXd Aup = positive_part(A.upper), Aum = negative_part(A.upper);
  // eq. (Interval2)
  return {Alp * xlp - Aup * xlm - Alm * xup + Aum * xum,
          Aup * xup - Alp * xum - Aum * xlp + Alm * xlm};
}

IntervalMatrix similarity_enclosure(const Eigen::MatrixXd& S_inverse, const IntervalMatrix& D,
                                    const Eigen::MatrixXd& S) {
  LPVBOX_DEMAND(S_inverse.cols() == D.lower.rows() && D.lower.cols() == S.rows());
  // (S^-1 D S)_ij = sum_kl c_ijkl D_kl with c_ijkl = (S^-1)_ik S_lj; c^+ = Si^+ S^+ + Si^- S^-,
  // c^- = Si^+ S^- + Si^- S^+, so the exact range is sum_kl c^+ [D_lo, D_hi] - c^- [D_lo, D_hi].
  const Eigen::MatrixXd Sip = positive_part(S_inverse), Sim = negative_part(S_inverse);
  const Eigen::MatrixXd Sp = positive_part(S), Sm = negative_part(S);
  const Eigen::MatrixXd same_sign_hi = Sip * D.upper * Sp + Sim * D.upper * Sm;
  const Eigen::MatrixXd same_sign_lo = Sip * D.lower * Sp + Sim * D.lower * Sm;
  const Eigen::MatrixXd cross_hi = Sip * D.upper * Sm + Sim * D.upper * Sp;
  const Eigen::MatrixXd cross_lo = Sip * D.lower * Sm + Sim * D.lower * Sp;
  return {same_sign_lo - cross_hi, same_sign_hi - cross_lo};
}

}  // namespace lpvbox
