/// @file
/// Measurements for issue 4, parts 2 and 5 (docs/benchmarks.md, sections "Guaranteed integration"
/// and "Aggregation of the vertex term"). Not a Google Benchmark program and not run in CI: it
/// prints tables.
///
///  1. Tightness of the guaranteed integrator on the motivating example (dt = 0.01): width at
///     t = 10 s against the exact continuous-time predictor's width
///     0.2 + 0.9 e^-5 + 0.2 (1 - e^{-(10 - ln(16)/1.5)/2}).
///  2. Aggregation sum / max / max_lemma1, guaranteed and euler, on random 4-state systems with 8
///     polytope vertices: final width (t = 2 s) and validate()'s width_ratio (exact trajectories,
///     check_predictions: the same 200 trajectories for the six predictions of a system).
///  3. The coupled two-vehicle longitudinal model of spec/highway.md, 16 (or 8) corners of the
///     parameter box, dt = 1/15 s, horizon 2 s: position widths at 2 s for each aggregation, with
///     predict()'s own choice of coordinates and with the direct split A0 = M - N forced.

#include <lpvbox/certificate/certification_diagnosis.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>
#include <lpvbox/validation/exact_trajectory.hpp>
#include <lpvbox/validation/validate.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using lpvbox::Aggregation;
using lpvbox::IntegratorKind;
using lpvbox::spectral_abscissa;  // the library's (certification_diagnosis.hpp)

constexpr Aggregation kAggregations[] = {Aggregation::sum, Aggregation::max,
                                         Aggregation::max_lemma1};
constexpr IntegratorKind kIntegrators[] = {IntegratorKind::guaranteed, IntegratorKind::euler};

std::string name_of(Aggregation a) { return std::string(lpvbox::to_string(a)); }
std::string name_of(IntegratorKind k) { return std::string(lpvbox::to_string(k)); }

double width(const lpvbox::Prediction& p, Eigen::Index k, Eigen::Index i) {
  return p.upper(k, i) - p.lower(k, i);
}
double max_width(const lpvbox::Prediction& p, Eigen::Index k) {
  double w = 0.0;
  for (Eigen::Index i = 0; i < p.lower.cols(); ++i) w = std::max(w, width(p, k, i));
  return w;
}

// ---------------------------------------------------------------------------------------------
// 1. Motivating example.

void tightness() {
  const double exact = 0.2 + 0.9 * std::exp(-5.0) +
                       0.2 * (1.0 - std::exp(-(10.0 - std::log(16.0) / 1.5) / 2.0));
  std::printf("## 1. Motivating example, width at t = 10 s (exact continuous-time predictor: %.9f)\n\n",
              exact);
  std::printf("| integrator | aggregation | dt | width at 10 s | ratio to exact | upper at 1 s |\n");
  std::printf("|:---|:---|---:|---:|---:|---:|\n");
  const lpvbox::LpvSystem system = lpvbox::examples::motivating_example();
  for (const double dt : {0.01, 0.001}) {
    for (const IntegratorKind kind : kIntegrators) {
      for (const Aggregation a : kAggregations) {
        lpvbox::PredictionOptions o;
        o.integrator = kind;
        o.aggregation = a;
        o.dt = dt;
        o.horizon = 10.0;
        const lpvbox::Prediction p = lpvbox::predict(system, o);
        const double w = width(p, p.index_at(10.0), 0);
        std::printf("| %s | %s | %g | %.9f | %.6f | %.6f |\n", name_of(kind).c_str(),
                    name_of(a).c_str(), dt, w, w / exact, p.upper(p.index_at(1.0), 0));
      }
    }
  }
  std::printf("\n(a true trajectory reaches 0.2 + 0.9 e^-0.5 = %.6f at t = 1 s)\n\n",
              0.2 + 0.9 * std::exp(-0.5));
}

// ---------------------------------------------------------------------------------------------
// 2. Random vehicle-size systems: n = 4, 8 vertices.

/// A0 = -(n+1) I + 0.5 U(0,1) off the diagonal (Metzler, Hurwitz by Gershgorin; with
/// `metzler` false, 0.5 U(-1,1) off the diagonal, then choose_metzler_transform decides), vertex
/// entries `scale` U(-1,1), B = I, d in [-0.1, 0.1], x0 a unit box around a point of [-1,1]^n.
/// Like bench_predictor_step's make_case. With `scale` <= 0 the vertices are scaled so that the
/// sum predictor's symmetric mode M + N + Delta A_+ + Delta A_- (identity coordinates) has
/// abscissa -0.25: the sum is close to its stability limit.
lpvbox::LpvSystem random_vehicle_size(std::uint64_t seed, double scale, bool metzler) {
  constexpr Eigen::Index n = 4, vertices = 8;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  Eigen::MatrixXd A0 = -static_cast<double>(n + 1) * Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j) A0(i, j) = 0.5 * (metzler ? unit(rng) : sym(rng));
  std::vector<Eigen::MatrixXd> deltas;
  for (Eigen::Index v = 0; v < vertices; ++v) {
    Eigen::MatrixXd D(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) D(i, j) = sym(rng);
    deltas.push_back(std::move(D));
  }
  if (scale <= 0.0) {
    Eigen::MatrixXd M = A0, N = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i)
        if (i != j && A0(i, j) < 0) {
          M(i, j) = 0.0;
          N(i, j) = -A0(i, j);
        }
    Eigen::MatrixXd abs_sum = Eigen::MatrixXd::Zero(n, n);
    for (const auto& D : deltas) abs_sum += D.cwiseAbs();
    double lo = 0.0, hi = 10.0;  // bisection on the scale
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (spectral_abscissa(M + N + mid * abs_sum) < -0.25 ? lo : hi) = mid;
    }
    scale = lo;
  }
  for (auto& D : deltas) D *= scale;
  Eigen::VectorXd c(n);
  for (Eigen::Index i = 0; i < n; ++i) c(i) = sym(rng);
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(n, 0.5);
  lpvbox::LpvSystem system(lpvbox::UncertainDynamics::polytope(std::move(A0), std::move(deltas)),
                           Eigen::MatrixXd::Identity(n, n),
                           lpvbox::InputBounds::constant(Eigen::VectorXd::Constant(n, -0.1),
                                                         Eigen::VectorXd::Constant(n, 0.1)),
                           lpvbox::Box(c - half, c + half));
  system.dt = 0.01;
  system.horizon = 2.0;
  return system;
}

struct Row {
  std::string integrator, aggregation;
  double final_width = 0, final_width_sum = 0, width_ratio = 0;
  long long violations = 0;
};

void random_systems() {
  std::printf("## 2. Random systems, n = 4, 8 vertices, dt = 0.01, t = 2 s "
              "(validate: 200 exact trajectories, seed 1)\n\n");
  std::printf("final width = max over states of (upper - lower) at 2 s; / sum = the same with the "
              "sum aggregation and the same integrator; width_ratio = validate's mean "
              "predicted / sampled-hull width\n\n");
  std::printf("| system | transform | integrator | aggregation | final width | / sum | width_ratio | violations |\n");
  std::printf("|:---|:---|:---|:---|---:|---:|---:|---:|\n");
  struct Kind {
    const char* label;
    double scale;
    bool metzler;
  };
  const Kind kinds[] = {{"Metzler A0, vertices 0.1 U(-1,1)", 0.1, true},
                        {"Metzler A0, vertices at sum's limit", 0.0, true},
                        {"non-Metzler A0, vertices 0.1 U(-1,1)", 0.1, false},
                        {"non-Metzler A0, vertices at sum's limit", 0.0, false}};
  constexpr int kSeeds = 5;
  for (const Kind& kind : kinds) {
    // Geometric means over seeds of width(max)/width(sum) etc.
    double log_ratio[2][3] = {};
    double log_wr[2][3] = {};
    int count = 0;
    for (int s = 0; s < kSeeds; ++s) {
      const std::uint64_t seed = 20190611 + 100 * static_cast<std::uint64_t>(s);
      const lpvbox::LpvSystem system = random_vehicle_size(seed, kind.scale, kind.metzler);
      std::vector<lpvbox::Prediction> predictions;
      for (const IntegratorKind k : kIntegrators)
        for (const Aggregation a : kAggregations) {
          lpvbox::PredictionOptions o;
          o.integrator = k;
          o.aggregation = a;
          predictions.push_back(lpvbox::predict(system, o));
        }
      lpvbox::validation::ValidationOptions vo;
      vo.runs = 200;
      vo.seed = 1;
      const auto reports = lpvbox::validation::check_predictions(system, predictions, vo);
      const std::string transform(lpvbox::to_string(predictions[0].transform->method));
      for (int ki = 0; ki < 2; ++ki) {
        const lpvbox::Prediction& sum = predictions[3 * ki];
        const double ws = max_width(sum, sum.steps());
        for (int ai = 0; ai < 3; ++ai) {
          const lpvbox::Prediction& p = predictions[3 * ki + ai];
          const auto& r = reports[3 * ki + ai];
          const double w = max_width(p, p.steps());
          log_ratio[ki][ai] += std::log(w / ws);
          log_wr[ki][ai] += std::log(r.width_ratio);
          std::printf("| %s, seed %llu | %s | %s | %s | %.4g | %.4f | %.3f | %lld |\n", kind.label,
                      static_cast<unsigned long long>(seed), transform.c_str(),
                      name_of(kIntegrators[ki]).c_str(), name_of(kAggregations[ai]).c_str(), w,
                      w / ws, r.width_ratio, r.violations);
        }
      }
      ++count;
    }
    for (int ki = 0; ki < 2; ++ki)
      for (int ai = 0; ai < 3; ++ai)
        std::printf("| **%s, geometric mean of %d** | | %s | %s | | **%.4f** | **%.3f** | |\n",
                    kind.label, count, name_of(kIntegrators[ki]).c_str(),
                    name_of(kAggregations[ai]).c_str(), std::exp(log_ratio[ki][ai] / count),
                    std::exp(log_wr[ki][ai] / count));
  }
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------------
// 3. The coupled two-vehicle longitudinal model of spec/highway.md.

constexpr double kT = 2.5, kD0 = 10.0, kV0 = 25.0;

Eigen::MatrixXd vehicle_matrix(double th1, double th2, double th3, double th1f) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  A(2, 0) = -th3;
  A(2, 1) = th3;
  A(2, 2) = -th1 - th2 - th3 * kT;
  A(2, 3) = th2;
  A(3, 3) = -th1f;
  return A;
}

/// Z = [x_i, x_f, v_i, v_f], Z' = A(theta)(Z - Z_c) + d, Z_c = [-d0 - v0 T, 0, v0, v0],
/// d = [v0 + w_i, v0 + w_f, 0, 0], |w| <= 1 m/s. theta1..3 and theta1f in [0.5, 1.5] x nominal
/// (0.3, 0.3, 2.0, 0.3); `tied`: theta1f = theta1 (8 corners), otherwise 16 corners.
/// Z(0) = [0, 40, 25, 23] (a point): the distance term is active (40 < d0 + v T = 72.5).
lpvbox::LpvSystem vehicle_system(bool tied) {
  const double n1 = 0.3, n2 = 0.3, n3 = 2.0;
  const Eigen::MatrixXd A0 = vehicle_matrix(n1, n2, n3, n1);
  std::vector<Eigen::MatrixXd> vertices;
  const int corners = tied ? 8 : 16;
  for (int c = 0; c < corners; ++c) {
    const auto pick = [c](int bit, double nominal) {
      return ((c >> bit) & 1) != 0 ? 1.5 * nominal : 0.5 * nominal;
    };
    const double th1 = pick(0, n1), th2 = pick(1, n2), th3 = pick(2, n3);
    const double th1f = tied ? th1 : pick(3, n1);
    vertices.push_back(vehicle_matrix(th1, th2, th3, th1f) - A0);
  }
  Eigen::VectorXd lo(4), hi(4), z0(4), zc(4);
  lo << kV0 - 1.0, kV0 - 1.0, 0.0, 0.0;
  hi << kV0 + 1.0, kV0 + 1.0, 0.0, 0.0;
  z0 << 0.0, 40.0, 25.0, 23.0;
  zc << -kD0 - kV0 * kT, 0.0, kV0, kV0;
  lpvbox::LpvSystem system(lpvbox::UncertainDynamics::polytope(A0, std::move(vertices)),
                           Eigen::MatrixXd::Identity(4, 4), lpvbox::InputBounds::constant(lo, hi),
                           lpvbox::Box(z0, z0), zc);
  system.name = tied ? "two-vehicle (8 corners)" : "two-vehicle (16 corners)";
  system.state_names = {"x_i", "x_f", "v_i", "v_f"};
  system.dt = 1.0 / 15.0;
  system.horizon = 2.0;
  return system;
}

/// The novel predictor run in the model's own coordinates (A0 = M - N split inside
/// PolytopicPredictor), whatever choose_metzler_transform would pick: a Prediction built by hand
/// (grid, bounds and, for guaranteed, the tube), centre added outward by one ulp.
lpvbox::Prediction run_own_coordinates(const lpvbox::LpvSystem& system, IntegratorKind kind,
                                       Aggregation aggregation) {
  const Eigen::Index n = system.state_dimension();
  const double dt = system.dt;
  const Eigen::Index steps = lpvbox::step_count(system.horizon, dt);
  const lpvbox::PolytopicPredictor predictor(system.dynamics(), system.B(), system.input(),
                                             aggregation);
  lpvbox::Prediction p;
  p.name = system.name;
  p.method = lpvbox::Method::novel;
  p.integrator = kind;
  p.aggregation = aggregation;
  p.dt = dt;
  p.t.resize(steps + 1);
  for (Eigen::Index k = 0; k <= steps; ++k) p.t(k) = static_cast<double>(k) * dt;
  p.lower.resize(steps + 1, n);
  p.upper.resize(steps + 1, n);
  const Eigen::VectorXd& c = system.center();
  Eigen::VectorXd lower = system.x0().lower - c, upper = system.x0().upper - c;
  for (Eigen::Index i = 0; i < n; ++i) {
    lower(i) = std::nextafter(lower(i), -HUGE_VAL);
    upper(i) = std::nextafter(upper(i), HUGE_VAL);
  }
  const auto store = [&](lpvbox::TimeSeries& lo, lpvbox::TimeSeries& hi, Eigen::Index k,
                         const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
    for (Eigen::Index i = 0; i < n; ++i) {
      lo(k, i) = std::nextafter(l(i) + c(i), -HUGE_VAL);
      hi(k, i) = std::nextafter(u(i) + c(i), HUGE_VAL);
    }
  };
  store(p.lower, p.upper, 0, lower, upper);
  if (kind == IntegratorKind::guaranteed) {
    lpvbox::GuaranteedIntegrator integrator(n);
    lpvbox::TimeSeries tl(steps, n), tu(steps, n);
    Eigen::VectorXd tube_lower(n), tube_upper(n);
    for (Eigen::Index k = 0; k < steps; ++k) {
      integrator.step_enclosed(predictor, static_cast<double>(k) * dt, dt, lower, upper,
                               tube_lower, tube_upper);
      store(p.lower, p.upper, k + 1, lower, upper);
      store(tl, tu, k, tube_lower, tube_upper);
    }
    p.tube_lower = std::move(tl);
    p.tube_upper = std::move(tu);
  } else {
    lpvbox::EulerIntegrator integrator(n);
    for (Eigen::Index k = 0; k < steps; ++k) {
      integrator.step(predictor, static_cast<double>(k) * dt, dt, lower, upper);
      store(p.lower, p.upper, k + 1, lower, upper);
    }
  }
  return p;
}

/// Hull at the final time of the exact trajectories that hold one vertex and one corner of the
/// input throughout (x0 is a point): a lower bound of the true reachable width.
Eigen::VectorXd hold_hull_width(const lpvbox::LpvSystem& system) {
  const Eigen::Index n = system.state_dimension();
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, HUGE_VAL), hi = -lo;
  const std::vector<double> times{system.horizon};
  for (const auto& D : system.dynamics().vertices()) {
    for (int w = 0; w < 4; ++w) {
      lpvbox::validation::SwitchingScenario sc;
      lpvbox::validation::Mode mode;
      mode.A = system.dynamics().A0() + D;
      mode.input_weight = Eigen::VectorXd::Zero(4);
      mode.input_weight(0) = (w & 1) != 0 ? 1.0 : 0.0;
      mode.input_weight(1) = (w & 2) != 0 ? 1.0 : 0.0;
      sc.modes.push_back(mode);
      const lpvbox::TimeSeries x =
          lpvbox::validation::exact_trajectory(system, sc, system.x0().lower, times);
      for (Eigen::Index i = 0; i < n; ++i) {
        lo(i) = std::min(lo(i), x(0, i));
        hi(i) = std::max(hi(i), x(0, i));
      }
    }
  }
  return hi - lo;
}

void vehicle_model() {
  std::printf("## 3. Two-vehicle longitudinal model (spec/highway.md), dt = 1/15 s, t = 2 s\n\n");
  for (const bool tied : {false, true}) {
    const lpvbox::LpvSystem system = vehicle_system(tied);
    const Eigen::MatrixXd& A0 = system.dynamics().A0();
    const auto eig = Eigen::EigenSolver<Eigen::MatrixXd>(A0, false).eigenvalues();
    std::printf("### %s\n\nA0 eigenvalues:", system.name.c_str());
    for (Eigen::Index i = 0; i < eig.size(); ++i)
      std::printf(" %.4g%+.4gi", eig(i).real(), eig(i).imag());
    std::printf("\n\n");
    std::string chosen = "(none)";
    try {
      const lpvbox::MetzlerTransform t = lpvbox::choose_metzler_transform(A0);
      chosen = std::string(lpvbox::to_string(t.method));
      std::printf("choose_metzler_transform: %s, symmetric-mode abscissa %.4g, cond(S) %.3g: %s\n\n",
                  chosen.c_str(), t.symmetric_mode_abscissa, t.condition_number,
                  t.rationale.c_str());
    } catch (const std::exception& e) {
      std::printf("choose_metzler_transform throws: %s\n\n", e.what());
    }
    try {
      const lpvbox::MetzlerTransform t =
          lpvbox::make_metzler_transform(A0, lpvbox::TransformMethod::split);
      std::printf("split candidate: symmetric-mode abscissa %.4g (M + N + Delta A_+ + Delta A_-: %.4g)\n\n",
                  t.symmetric_mode_abscissa,
                  spectral_abscissa(t.metzler_part + t.remainder + system.dynamics().delta_plus() +
                                    system.dynamics().delta_minus()));
    } catch (const std::exception& e) {
      std::printf("split candidate throws: %s\n\n", e.what());
    }
    const Eigen::VectorXd hull = hold_hull_width(system);
    std::printf("exact hold runs (%zu vertices x 4 input corners), width at 2 s: x_i %.4g m, "
                "x_f %.4g m, v_i %.4g m/s, v_f %.4g m/s\n\n",
                system.dynamics().vertices().size(), hull(0), hull(1), hull(2), hull(3));
    std::printf("| coordinates | integrator | aggregation | x_i width [m] | x_f width [m] | "
                "v_i width [m/s] | x_i at 1 s [m] | width_ratio | violations |\n");
    std::printf("|:---|:---|:---|---:|---:|---:|---:|---:|---:|\n");
    lpvbox::validation::ValidationOptions vo;
    vo.runs = 200;
    vo.seed = 1;
    for (const bool own : {false, true}) {
      std::vector<lpvbox::Prediction> predictions;
      std::vector<std::string> labels;
      for (const IntegratorKind k : kIntegrators)
        for (const Aggregation a : kAggregations) {
          const std::string label = name_of(k) + " | " + name_of(a);
          try {
            if (own) {
              predictions.push_back(run_own_coordinates(system, k, a));
            } else {
              lpvbox::PredictionOptions o;
              o.integrator = k;
              o.aggregation = a;
              predictions.push_back(lpvbox::predict(system, o));
            }
            labels.push_back(label);
          } catch (const std::exception& e) {
            std::printf("| %s | %s | predict() throws: %s | | | | | | |\n",
                        own ? "split (own)" : ("predict(): " + chosen).c_str(), label.c_str(),
                        e.what());
          }
        }
      std::vector<lpvbox::validation::ValidationReport> reports;
      bool finite = true;
      for (const auto& p : predictions) finite = finite && p.lower.allFinite() && p.upper.allFinite();
      if (!predictions.empty() && finite)
        reports = lpvbox::validation::check_predictions(system, predictions, vo);
      for (std::size_t j = 0; j < predictions.size(); ++j) {
        const lpvbox::Prediction& p = predictions[j];
        const Eigen::Index K = p.steps();
        char ratio[32] = "-", violations[32] = "-";
        if (!reports.empty()) {
          std::snprintf(ratio, sizeof ratio, "%.4g", reports[j].width_ratio);
          std::snprintf(violations, sizeof violations, "%lld", reports[j].violations);
        }
        std::printf("| %s | %s | %.4g | %.4g | %.4g | %.4g | %s | %s |\n",
                    own ? "split A0 = M - N (own coordinates)" : ("predict(): " + chosen).c_str(),
                    labels[j].c_str(), width(p, K, 0), width(p, K, 1), width(p, K, 2),
                    width(p, p.index_at(1.0), 0), ratio, violations);
      }
    }
    std::printf("\n");
  }
}

}  // namespace

int main() {
  try {
    tightness();
    random_systems();
    vehicle_model();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "measure_aggregation: %s\n", e.what());
    return 1;
  }
  return 0;
}
