#include <lpvbox/errors.hpp>

#include "prediction_detail.hpp"

namespace lpvbox::detail {

void predict_subdivision(const LpvSystem&, const PredictionOptions&, Eigen::Index, Prediction&) {
  throw InputError("--method: subdivision is not available in this version of lpvbox; use "
                   "--method novel (or naive, the baseline)");
}

}  // namespace lpvbox::detail
