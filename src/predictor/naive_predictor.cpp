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
  // eq. (IP_direct), one column of each matrix at a time so that the six products share a
  // single pass over memory and need no temporaries.
  for (Eigen::Index j = 0; j < lower.size(); ++j) {
    const double lp = std::max(lower(j), 0.0), lm = std::max(-lower(j), 0.0);
    const double up = std::max(upper(j), 0.0), um = std::max(-upper(j), 0.0);
    lower_rate += lp * lower_plus_.col(j) - lm * upper_plus_.col(j) - up * lower_minus_.col(j) +
                  um * upper_minus_.col(j);
    upper_rate += up * upper_plus_.col(j) - um * lower_plus_.col(j) - lp * upper_minus_.col(j) +
                  lm * lower_minus_.col(j);
  }
}

}  // namespace lpvbox
