#include <lpvbox/errors.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <algorithm>

namespace lpvbox {

PolytopicPredictor::PolytopicPredictor(const UncertainDynamics& dynamics,
                                       const Eigen::MatrixXd& B, InputBounds input)
    : split_(dynamics.A0()),
      delta_plus_(dynamics.delta_plus()),
      delta_minus_(dynamics.delta_minus()),
      input_term_(B, std::move(input)) {
  LPVBOX_DEMAND(B.rows() == dynamics.dimension());
  LPVBOX_DEMAND((delta_plus_.array() >= 0.0).all() && (delta_minus_.array() >= 0.0).all());
  // A0 = M - N (MetzlerSplit); N = 0 for a Metzler A0 and then its product is skipped.
  has_remainder_ = !split_.is_exact();
}

void PolytopicPredictor::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                    const Eigen::Ref<const Eigen::VectorXd>& upper,
                                    Eigen::Ref<Eigen::VectorXd> lower_rate,
                                    Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  input_term_.evaluate(t, lower_rate, upper_rate);
  // eq. (IP_main), column by column: one pass over the three matrices, no temporaries. Raw
  // restrict pointers let the compiler keep the rates in registers across columns.
  const Eigen::Index n = lower.size();
  double* __restrict lr = lower_rate.data();
  double* __restrict ur = upper_rate.data();
  const double* __restrict m = split_.metzler_part.data();
  const double* __restrict dp = delta_plus_.data();
  const double* __restrict dm = delta_minus_.data();
  for (Eigen::Index j = 0; j < n; ++j, m += n, dp += n, dm += n) {
    const double xl = lower(j), xu = upper(j);
    const double xl_minus = std::max(-xl, 0.0), xu_plus = std::max(xu, 0.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      lr[i] += xl * m[i] - xl_minus * dp[i] - xu_plus * dm[i];
      ur[i] += xu * m[i] + xu_plus * dp[i] + xl_minus * dm[i];
    }
  }
  if (has_remainder_) {
    // Crosswise bounds of -N x for x in [lower, upper], N >= 0.
    lower_rate.noalias() -= split_.remainder * upper;
    upper_rate.noalias() -= split_.remainder * lower;
  }
}

}  // namespace lpvbox
