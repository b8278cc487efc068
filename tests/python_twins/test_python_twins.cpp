// Twins of python/tests/test_twins.py (issue 7): the same tests, with the same names, through
// the C++ API; the Python file checks that both name the same tests.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <string>
#include <vector>
#include <cmath>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

PredictionOptions euler(Method method, double dt, double horizon) {
  PredictionOptions options;
  options.method = method;
  options.integrator = IntegratorKind::euler;
  options.dt = dt;
  options.horizon = horizon;
  return options;
}

/// The paper's two-vehicle longitudinal model (Section VI-D, LPV formulation), Z = (x_i, x_f,
/// v_i, v_f): v0 = 20 m/s, d0 = 10 m, time gap T = 1 s, so Z_c = (-d0 - v0 T, 0, v0, v0) and
/// d = (v0, v0, 0, 0); theta_1 in [0.2, 0.4], theta_2 in [0.1, 0.3], theta_3 in [0.05, 0.15],
/// theta_f1 in [0.2, 0.4] (1/s).
/// A(theta) of that model with each theta_j = lo_j + s (hi_j - lo_j), written out from the
/// paper's matrix (rows x_i, x_f, v_i, v_f).
MatrixXd vehicle_matrix(double s) {
  const double th1 = 0.2 + 0.2 * s, th2 = 0.1 + 0.2 * s, th3 = 0.05 + 0.1 * s, thf = 0.2 + 0.2 * s;
  MatrixXd A(4, 4);
  A << 0, 0, 1, 0,  //
      0, 0, 0, 1,   //
      -th3, th3, -th1 - th2 - th3, th2, //
      0, 0, 0, -thf;
  return A;
}

LpvSystem vehicle_system() {
  MatrixXd A = MatrixXd::Zero(4, 4);
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  MatrixXd M1 = MatrixXd::Zero(4, 4), M2 = MatrixXd::Zero(4, 4), M3 = MatrixXd::Zero(4, 4),
           M4 = MatrixXd::Zero(4, 4);
  M1(2, 2) = -1.0;
  M2(2, 2) = -1.0;
  M2(2, 3) = 1.0;
  M3(2, 0) = -1.0;
  M3(2, 1) = 1.0;
  M3(2, 2) = -1.0;
  M4(3, 3) = -1.0;
  const std::vector<AffineTerm> terms = {{"theta_1", 0.2, 0.4, M1},
                                         {"theta_2", 0.1, 0.3, M2},
                                         {"theta_3", 0.05, 0.15, M3},
                                         {"theta_f1", 0.2, 0.4, M4}};
  VectorXd d(4), center(4), x0_lower(4), x0_upper(4);
  d << 20.0, 20.0, 0.0, 0.0;
  center << -30.0, 0.0, 20.0, 20.0;
  x0_lower << 0.0, 30.0, 19.0, 19.0;
  x0_upper << 1.0, 31.0, 21.0, 21.0;
  return LpvSystem(UncertainDynamics::affine(A, terms), MatrixXd::Identity(4, 4),
                   InputBounds::constant(d, d), Box(x0_lower, x0_upper), center);
}

std::string input_error_message(const auto& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

TEST(PythonTwins, test_motivating_example_novel_bounds) {
  const Prediction p = predict(examples::motivating_example(), euler(Method::novel, 0.01, 1.0));
  const Eigen::Index k = p.index_at(1.0);
  EXPECT_DOUBLE_EQ(p.t(k), 1.0);
  EXPECT_NEAR(p.lower(k, 0), 0.168650, 5e-7);
  EXPECT_NEAR(p.upper(k, 0), 0.745193, 5e-7);
}

TEST(PythonTwins, test_motivating_example_naive_bounds) {
  const Prediction p = predict(examples::motivating_example(), euler(Method::naive, 0.01, 1.0));
  const Eigen::Index k = p.index_at(1.0);
  EXPECT_NEAR(p.lower(k, 0), -0.677791, 5e-7);
  EXPECT_NEAR(p.upper(k, 0), 1.235477, 5e-7);
}

TEST(PythonTwins, test_oscillatory_example_rotating) {
  // examples/models/oscillatory.json (eigenvalues -0.5 +- 2i): the rotating coordinates, bounded
  // at 10 s below 8 times the sampled hull of the issue (8 x 0.135 = 1.08), and certified.
  const LpvSystem system = io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/oscillatory.json");
  const MetzlerTransform t = choose_metzler_transform(system.dynamics().A0());
  EXPECT_EQ(to_string(t.method), "rotating");
  ASSERT_EQ(t.frame.frequencies().size(), 1u);
  EXPECT_NEAR(t.frame.frequencies()[0], 2.0, 1e-12);
  const Prediction p = predict(system);
  const Eigen::Index k = p.index_at(10.0);
  EXPECT_LT(p.upper(k, 0) - p.lower(k, 0), 1.08);
  EXPECT_LT(p.upper(k, 1) - p.lower(k, 1), 1.08);
  EXPECT_TRUE(certify(system).feasible);
}

TEST(PythonTwins, test_complex_example_intersected) {
  // examples/models/complex-eigenvalues.json: the stable bases are the real Jordan one (chosen)
  // and the rotating one; the default runs both and is nowhere wider than the chosen alone.
  const LpvSystem system =
      io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/complex-eigenvalues.json");
  const std::vector<MetzlerTransform> bases = intersection_bases(system.dynamics().A0());
  ASSERT_EQ(bases.size(), 2u);
  EXPECT_EQ(to_string(bases[0].method), "real-jordan");
  EXPECT_EQ(to_string(bases[1].method), "rotating");
  const Prediction both = predict(system);
  PredictionOptions single;
  single.coordinates = Coordinates::single;
  const Prediction alone = predict(system, single);
  EXPECT_EQ(to_string(both.transform->method), "real-jordan");
  ASSERT_EQ(both.intersected_with.size(), 1u);
  EXPECT_EQ(to_string(both.intersected_with[0]), "rotating");
  EXPECT_TRUE(alone.intersected_with.empty());
  for (Eigen::Index k = 0; k <= alone.steps(); ++k) {
    for (Eigen::Index i = 0; i < alone.lower.cols(); ++i) {
      const double slack = 1e-9 * (1.0 + std::abs(alone.lower(k, i)) + std::abs(alone.upper(k, i)));
      EXPECT_GE(both.lower(k, i), alone.lower(k, i) - slack);
      EXPECT_LE(both.upper(k, i), alone.upper(k, i) + slack);
    }
  }
  try {
    parse_coordinates("both", "PredictionOptions::coordinates");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of intersect, single, got 'both'"), std::string::npos);
  }
}

TEST(PythonTwins, test_vehicle_size_system) {
  const LpvSystem system = vehicle_system();
  const Prediction p = predict(system, euler(Method::novel, 0.01, 2.0));
  ASSERT_EQ(p.t.size(), 201);
  ASSERT_EQ(p.lower.cols(), 4);
  EXPECT_TRUE(p.lower.allFinite());
  EXPECT_TRUE(p.upper.allFinite());
  EXPECT_TRUE((p.lower.array() <= p.upper.array()).all());
  EXPECT_TRUE((p.lower.row(0).transpose().array() <= system.x0().lower.array()).all());
  EXPECT_TRUE((p.upper.row(0).transpose().array() >= system.x0().upper.array()).all());
  // True trajectories, independently of the predictor: constant theta at the lowest, middle
  // and highest corner of the parameter box, x0 at both corners of the initial box, each
  // integrated by classical RK4 (step 1e-3 s) on dz/dt = A(theta) z + d, z = x - x_c. They must
  // lie in the Euler bounds up to Euler's O(dt) error (10 dt relative).
  for (const double s : {0.0, 0.5, 1.0}) {
    const MatrixXd At = vehicle_matrix(s);
    for (const bool upper_corner : {false, true}) {
      VectorXd z = (upper_corner ? system.x0().upper : system.x0().lower) - system.center();
      const VectorXd d = system.input().at(0.0).lower;
      const auto f = [&](const VectorXd& y) -> VectorXd { return At * y + d; };
      for (int step = 1; step <= 2000; ++step) {
        const double h = 1e-3;
        const VectorXd k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                       k4 = f(z + h * k3);
        z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if (step % 1000 != 0) continue;
        const Eigen::Index k = p.index_at(step * h);
        for (Eigen::Index i = 0; i < 4; ++i) {
          const double x = z(i) + system.center()(i), tol = 0.1 * (1.0 + std::abs(x));
          EXPECT_GE(x, p.lower(k, i) - tol) << "s = " << s << ", state " << i;
          EXPECT_LE(x, p.upper(k, i) + tol) << "s = " << s << ", state " << i;
        }
      }
    }
  }
}

TEST(PythonTwins, test_bad_input_message) {
  EXPECT_EQ(input_error_message([] { io::parse_model(R"({"format": "lpvbox/2"})", "bad.json"); }),
            R"(bad.json: format: expected "lpvbox/1", got "lpvbox/2")");
  // The library names the field; Python renames it to the keyword argument (module.cpp).
  EXPECT_EQ(input_error_message([] { parse_method("magic", "PredictionOptions::method"); }),
            "PredictionOptions::method: expected one of novel, naive, subdivision, got 'magic'");
  EXPECT_EQ(
      input_error_message([] { parse_aggregation("mean", "PredictionOptions::aggregation"); }),
      "PredictionOptions::aggregation: expected one of sum, max, max-lemma1, got 'mean'");
}

}  // namespace
}  // namespace lpvbox
