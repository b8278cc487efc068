#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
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
}

void NaivePredictor::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper,
                                Eigen::Ref<Eigen::VectorXd> lower_rate,
                                Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  input_term_.evaluate(t, lower_rate, upper_rate);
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
