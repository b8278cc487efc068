#include <lpvbox/errors.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <algorithm>

namespace lpvbox {

PolytopicPredictor::PolytopicPredictor(const UncertainDynamics& dynamics,
                                       const Eigen::MatrixXd& B, InputBounds input)
    : metzler_part_(dynamics.A0()),
      remainder_(Eigen::MatrixXd::Zero(dynamics.dimension(), dynamics.dimension())),
      delta_plus_(dynamics.delta_plus()),
      delta_minus_(dynamics.delta_minus()),
      input_term_(B, std::move(input)) {
  LPVBOX_DEMAND(B.rows() == dynamics.dimension());
  LPVBOX_DEMAND((delta_plus_.array() >= 0.0).all() && (delta_minus_.array() >= 0.0).all());
  // A0 = M - N with M Metzler, N >= 0 (MetzlerTransform); N = 0 for a Metzler A0.
  for (Eigen::Index j = 0; j < metzler_part_.cols(); ++j)
    for (Eigen::Index i = 0; i < metzler_part_.rows(); ++i)
      if (i != j && metzler_part_(i, j) < 0.0) {
        remainder_(i, j) = -metzler_part_(i, j);
        metzler_part_(i, j) = 0.0;
        has_remainder_ = true;
      }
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
  const double* __restrict m = metzler_part_.data();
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
    lower_rate.noalias() -= remainder_ * upper;
    upper_rate.noalias() -= remainder_ * lower;
  }
}

}  // namespace lpvbox
