#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>

#include <algorithm>

namespace lpvbox {

NaivePredictor::NaivePredictor(const IntervalMatrix& hull, const Eigen::MatrixXd& B,
                               InputBounds input)
    : lower_plus_(positive_part(hull.lower)),
      lower_minus_(negative_part(hull.lower)),
      upper_plus_(positive_part(hull.upper)),
      upper_minus_(negative_part(hull.upper)),
      input_term_(B, std::move(input)) {
  LPVBOX_DEMAND(hull.is_valid() && hull.lower.rows() == hull.lower.cols());
  LPVBOX_DEMAND(B.rows() == hull.lower.rows());
  zero_ = Eigen::MatrixXd::Zero(hull.lower.rows(), hull.lower.cols());
  row_sums_ = hull.lower.cwiseAbs().cwiseMax(hull.upper.cwiseAbs()).rowwise().sum();
}

void NaivePredictor::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper,
                                Eigen::Ref<Eigen::VectorXd> lower_rate,
                                Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  input_term_.evaluate(t, lower_rate, upper_rate);
  add_state_term(lower, upper, lower_rate, upper_rate);
}

void NaivePredictor::remainder_bounds(double t0, double t1,
                                      const Eigen::Ref<const Eigen::VectorXd>& lower,
                                      const Eigen::Ref<const Eigen::VectorXd>& upper,
                                      Eigen::Ref<Eigen::VectorXd> remainder_lower,
                                      Eigen::Ref<Eigen::VectorXd> remainder_upper) const {
  input_term_.enclose(t0, t1, remainder_lower, remainder_upper);
  const Eigen::Index n = lower.size();
  // Each row adds at most 2n nonzero products (x^+ and x^- are never both nonzero), each bounded by max(|A_lo|, |A_hi|) ||x||_inf,
  // to the input bound (itself already enclosed).
  double input_norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    input_norm = std::max({input_norm, std::abs(remainder_lower(i)), std::abs(remainder_upper(i))});
  }
  add_state_term(lower, upper, remainder_lower, remainder_upper);
  const double x_norm = std::max(lower.cwiseAbs().maxCoeff(), upper.cwiseAbs().maxCoeff());
  const double g = rounding::gamma(4 * static_cast<int>(n) + 2);
  const double eta = rounding::underflow(4 * static_cast<int>(n) + 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double pad = g * (2.0 * row_sums_(i) * x_norm + input_norm) + eta;
    remainder_lower(i) -= pad;
    remainder_upper(i) += pad;
  }
}

void NaivePredictor::add_state_term(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                    const Eigen::Ref<const Eigen::VectorXd>& upper,
                                    Eigen::Ref<Eigen::VectorXd> lower_rate,
                                    Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  // eq. (IP_direct), one column of each matrix at a time so that the eight products share a
  // single pass over memory and need no temporaries.
  const Eigen::Index n = lower.size();
  double* __restrict lr = lower_rate.data();
  double* __restrict ur = upper_rate.data();
  const double* __restrict alp = lower_plus_.data();
  const double* __restrict alm = lower_minus_.data();
  const double* __restrict aup = upper_plus_.data();
  const double* __restrict aum = upper_minus_.data();
  for (Eigen::Index j = 0; j < n; ++j, alp += n, alm += n, aup += n, aum += n) {
    const double lp = std::max(lower(j), 0.0), lm = std::max(-lower(j), 0.0);
    const double up = std::max(upper(j), 0.0), um = std::max(-upper(j), 0.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      lr[i] += lp * alp[i] - lm * aup[i] - up * alm[i] + um * aum[i];
      ur[i] += up * aup[i] - um * alp[i] - lp * aum[i] + lm * alm[i];
    }
  }
}

}  // namespace lpvbox
