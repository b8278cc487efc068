// Interval prediction from Eigen matrices, without any file: a damped oscillator whose
// stiffness is unknown and may vary in time, driven by a bounded input.
//
//   dx/dt = [[0, 1], [-k(t), -c]] x + [0; 1] d(t),  k(t) in [1, 2], c = 3, d(t) in [-0.1, 0.1]

#include <lpvbox/prediction.hpp>

#include <cstdio>

int main() {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;

  MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, -3.0;
  MatrixXd K(2, 2);
  K << 0.0, 0.0, -1.0, 0.0;  // A(k) = A + k K with k in [1, 2]
  const auto dynamics = lpvbox::UncertainDynamics::affine(A, {{"k", 1.0, 2.0, K}});

  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const auto input = lpvbox::InputBounds::constant(VectorXd::Constant(1, -0.1),
                                                   VectorXd::Constant(1, 0.1));
  VectorXd x0_lower(2), x0_upper(2);
  x0_lower << 0.9, -0.1;
  x0_upper << 1.1, 0.1;
  lpvbox::LpvSystem system(dynamics, B, input, {x0_lower, x0_upper});
  system.state_names = {"position", "velocity"};

  lpvbox::PredictionOptions options;
  options.horizon = 5.0;
  options.dt = 0.01;
  const lpvbox::Prediction prediction = lpvbox::predict(system, options);

  std::printf("change of coordinates: %s (cond(S) = %.3g)\n",
              std::string(lpvbox::to_string(prediction.transform->method)).c_str(),
              prediction.transform->condition_number);
  for (const double t : {0.0, 1.0, 2.0, 5.0}) {
    const Eigen::Index k = prediction.index_at(t);
    std::printf("t = %.1f s: position in [%+.4f, %+.4f], velocity in [%+.4f, %+.4f]\n", t,
                prediction.lower(k, 0), prediction.upper(k, 0), prediction.lower(k, 1),
                prediction.upper(k, 1));
  }
  // The bounds must stay finite and ordered: a quick self-check that makes this example a test.
  const bool ok = prediction.lower.allFinite() && prediction.upper.allFinite() &&
                  (prediction.lower.array() <= prediction.upper.array()).all();
  return ok ? 0 : 1;
}
