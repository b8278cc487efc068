// Uses the installed lpvbox through its public headers only: the paper's motivating example
//   dx/dt = -theta(t) x + d(t),  theta in [0.5, 1.5],  d in [-0.1, 0.1],  x(0) in [1.0, 1.1],
// as the polytope A0 = -1.5 with vertices {0, 1}, predicted with the novel method (euler, 0.01 s).
// Exits 0 when the upper bound at t = 1 s is 0.745193 (an independent Euler computation).

#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/version.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <exception>

int main() {
  try {
    const auto dynamics = lpvbox::UncertainDynamics::polytope(
        Eigen::MatrixXd::Constant(1, 1, -1.5),
        {Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1)});
    const auto input = lpvbox::InputBounds::constant(Eigen::VectorXd::Constant(1, -0.1),
                                                     Eigen::VectorXd::Constant(1, 0.1));
    lpvbox::LpvSystem system(dynamics, Eigen::MatrixXd::Identity(1, 1), input,
                             {Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 1.1)});
    system.name = "motivating-example";
    system.state_names = {"x"};

    lpvbox::PredictionOptions options;
    options.method = lpvbox::Method::novel;
    options.integrator = lpvbox::IntegratorKind::euler;
    options.dt = 0.01;
    options.horizon = 10.0;
    const lpvbox::Prediction prediction = lpvbox::predict(system, options);

    const Eigen::Index k = prediction.index_at(1.0);
    const double lower = prediction.lower(k, 0);
    const double upper = prediction.upper(k, 0);
    std::printf("lpvbox %s: t = %.2f s, x in [%.6f, %.6f] (%ld steps)\n", lpvbox::version,
                prediction.t(k), lower, upper, static_cast<long>(prediction.steps()));
    const bool ok = prediction.steps() == 1000 && std::abs(prediction.t(k) - 1.0) < 1e-12 &&
                    std::abs(upper - 0.745193) < 1e-6 && std::abs(lower - 0.168650) < 1e-6;
    std::printf("%s\n", ok ? "consumer: OK" : "consumer: FAILED (expected [0.168650, 0.745193])");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
}
