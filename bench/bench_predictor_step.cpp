/// @file
/// Cost of one step of the interval predictors, of a plain-loop reference doing the same
/// arithmetic, of a 2 s horizon through lpvbox::predict(), and heap allocations per step.
/// docs/benchmarks.md has the command line and the results.
///
/// What is measured:
///  - BM_PolytopicStep / BM_NaiveStep: one EulerIntegrator::step (the predictor's derivative,
///    eq. IP_main resp. IP_direct, plus the Euler update) for n states and a random polytope
///    with `vertices` vertices. Time per iteration = time per step.
///  - BM_PolytopicDerivative: PolytopicPredictor::derivative alone (no Euler update).
///  - BM_ReferenceStep: the same six n x n matrix-vector products as the polytopic step
///    (A0 lower, A0 upper, dA+ lower^-, dA- upper^+, dA+ upper^+, dA- lower^-), the constant
///    input term and the Euler update, as plain loops over column-major arrays (no Eigen; one
///    64-byte-aligned std::vector<double> block, __restrict pointers), in a non-inlined
///    function like the library's step.
///  - BM_PairedRatio: polytopic step and reference timed in alternating chunks of 200 steps,
///    8 vertices; counters give both per-step times and the ratio.
///  - BM_PolytopicStepSplit: the polytopic step when A0 is not Metzler (the -N x crosswise
///    term of the split is active), n = 4, 8 vertices.
///  - BM_Horizon*: a 2 s horizon at dt = 0.01 (200 steps), n = 4, 8 vertices: predict() for
///    the novel and the naive method, the bare 200-step loop, the loop storing each step into
///    preallocated arrays, and the set-up pieces of predict() on their own.
///  - BM_AggregationEulerStep / BM_GuaranteedStep (issue 4): one EulerIntegrator::step resp. one
///    GuaranteedIntegrator::step_enclosed (grid bounds and the tube of the step) of the polytopic
///    predictor with aggregation 0 = sum, 1 = max, 2 = max_lemma1, same systems as above. The
///    guaranteed integrator builds its enclosure of Phi(dt) on the first step: that step is done
///    before timing (and before the allocation pass, which reports "first_step_allocs" apart).
///  - BM_PairedGuaranteedEuler: euler step and guaranteed step of the same predictor timed in
///    alternating 200-step chunks; counters give both per-step times and the ratio.
///  - BM_HorizonPredictGuaranteed / BM_HorizonPredictEulerAgg: the 2 s horizon through
///    predict(), novel method, guaranteed resp. euler, per aggregation (Phi is built inside each
///    call, as predict() builds a fresh integrator).
///
/// Every benchmark reports counters "allocs_per_step" (or "allocs_per_call"): calls to
/// malloc/calloc/realloc/posix_memalign/aligned_alloc counted through the interposed
/// allocator below, during an untimed pass that runs after construction (the first step is
/// included). operator new is covered because libstdc++'s operator new calls malloc.
///
/// The state is reset to x0 every 200 steps (the horizon) in the step benchmarks so that the
/// naive predictor, which diverges, never reaches inf/NaN or denormals.

#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

// ---------------------------------------------------------------------------------------------
// Allocation counting: this executable defines malloc & co., which interpose glibc's for the
// whole process (libstdc++'s operator new and Eigen's aligned_malloc call malloc), and forwards
// them to glibc's __libc_* entry points. Counting happens only while g_counting is set.

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};

inline void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  note_allocation();
  return __libc_realloc(ptr, size);
}
void free(void* ptr) noexcept { __libc_free(ptr); }
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note_allocation();
  return __libc_memalign(alignment, size);
}
}

namespace {

/// Counts the allocations made by `f()`.
template <class F>
std::uint64_t count_allocations(F&& f) {
  g_allocations.store(0, std::memory_order_relaxed);
  g_counting.store(true, std::memory_order_relaxed);
  f();
  g_counting.store(false, std::memory_order_relaxed);
  return g_allocations.load(std::memory_order_relaxed);
}

// ---------------------------------------------------------------------------------------------
// Random test systems.

constexpr double kDt = 0.01;
constexpr int kResetPeriod = 200;   // steps between resets of the state to x0 (a 2 s horizon)
constexpr int kAllocSteps = 1000;   // steps of the untimed allocation-counting pass
constexpr std::uint64_t kSeed = 20190611;

struct TestCase {
  lpvbox::UncertainDynamics dynamics;
  Eigen::MatrixXd B;
  lpvbox::InputBounds input;
  lpvbox::Box x0;
};

/// A0 = -(n+1) I + 0.5 U(0,1) off the diagonal (Metzler; Hurwitz by Gershgorin), vertices with
/// entries 0.1 U(-1,1), B = I, d in [-0.1, 0.1], x0 a unit box around a point of [-1,1]^n.
/// With `metzler` false, A0 gets negative off-diagonal entries too (0.5 U(-1,1)), so the
/// polytopic predictor uses its A0 = M - N split.
TestCase make_case(Eigen::Index n, Eigen::Index vertices, bool metzler = true) {
  std::mt19937_64 rng(kSeed + static_cast<std::uint64_t>(1000 * n + vertices) +
                      (metzler ? 0U : 7U));
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  Eigen::MatrixXd A0 = -static_cast<double>(n + 1) * Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j) A0(i, j) = 0.5 * (metzler ? unit(rng) : sym(rng));
  std::vector<Eigen::MatrixXd> deltas;
  for (Eigen::Index v = 0; v < vertices; ++v) {
    Eigen::MatrixXd D(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) D(i, j) = 0.1 * sym(rng);
    deltas.push_back(std::move(D));
  }
  Eigen::VectorXd c(n);
  for (Eigen::Index i = 0; i < n; ++i) c(i) = sym(rng);
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(n, 0.5);
  return TestCase{lpvbox::UncertainDynamics::polytope(std::move(A0), std::move(deltas)),
                  Eigen::MatrixXd::Identity(n, n),
                  lpvbox::InputBounds::constant(Eigen::VectorXd::Constant(n, -0.1),
                                                Eigen::VectorXd::Constant(n, 0.1)),
                  lpvbox::Box{c - half, c + half}};
}

// ---------------------------------------------------------------------------------------------
// One library step.

/// The step benchmark shared by both predictors.
void run_library_step(benchmark::State& state, const lpvbox::IntervalPredictor& predictor,
                      const lpvbox::Box& x0) {
  const Eigen::Index n = predictor.dimension();
  lpvbox::EulerIntegrator integrator(n);
  Eigen::VectorXd lower = x0.lower, upper = x0.upper;
  int k = 0;
  double t = 0.0;
  const auto one_step = [&] {
    integrator.step(predictor, t, kDt, lower, upper);
    benchmark::DoNotOptimize(lower.data());
    benchmark::DoNotOptimize(upper.data());
    benchmark::ClobberMemory();
    if (++k == kResetPeriod) {
      k = 0;
      t = 0.0;
      lower = x0.lower;  // same size: no reallocation
      upper = x0.upper;
    } else {
      t += kDt;
    }
  };
  const std::uint64_t allocations = count_allocations([&] {
    for (int s = 0; s < kAllocSteps; ++s) one_step();
  });
  if (!lower.allFinite() || !upper.allFinite()) state.SkipWithError("non-finite bounds");
  for (auto _ : state) one_step();
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / kAllocSteps;
  state.counters["n"] = static_cast<double>(n);
}

void BM_PolytopicStep(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
  run_library_step(state, predictor, tc.x0);
}

void BM_NaiveStep(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::NaivePredictor predictor(tc.dynamics.hull(), tc.B, tc.input);
  run_library_step(state, predictor, tc.x0);
}

void BM_PolytopicStepSplit(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1), /*metzler=*/false);
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
  if (predictor.remainder().isZero()) state.SkipWithError("expected a non-Metzler A0");
  run_library_step(state, predictor, tc.x0);
}

/// The derivative alone, at a fixed point (the Euler update and the state change are left out).
void BM_PolytopicDerivative(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
  const Eigen::Index n = predictor.dimension();
  Eigen::VectorXd lower = tc.x0.lower, upper = tc.x0.upper, lower_rate(n), upper_rate(n);
  const auto one = [&] {
    benchmark::DoNotOptimize(lower.data());
    benchmark::DoNotOptimize(upper.data());
    predictor.derivative(0.0, lower, upper, lower_rate, upper_rate);
    benchmark::DoNotOptimize(lower_rate.data());
    benchmark::DoNotOptimize(upper_rate.data());
    benchmark::ClobberMemory();
  };
  const std::uint64_t allocations = count_allocations([&] {
    for (int s = 0; s < kAllocSteps; ++s) one();
  });
  for (auto _ : state) one();
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / kAllocSteps;
}

// ---------------------------------------------------------------------------------------------
// Guaranteed integration and the aggregations (issue 4).

lpvbox::Aggregation aggregation_arg(std::int64_t a) {
  switch (a) {
    case 0: return lpvbox::Aggregation::sum;
    case 1: return lpvbox::Aggregation::max;
    default: return lpvbox::Aggregation::max_lemma1;
  }
}

/// One EulerIntegrator::step with the given aggregation (0 = sum is BM_PolytopicStep).
void BM_AggregationEulerStep(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input,
                                             aggregation_arg(state.range(2)));
  run_library_step(state, predictor, tc.x0);
}

/// One GuaranteedIntegrator::step_enclosed (bounds at t + dt and the tube on [t, t + dt]).
void BM_GuaranteedStep(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input,
                                             aggregation_arg(state.range(2)));
  const Eigen::Index n = predictor.dimension();
  lpvbox::GuaranteedIntegrator integrator(n);
  Eigen::VectorXd lower = tc.x0.lower, upper = tc.x0.upper, tube_lower(n), tube_upper(n);
  int k = 0;
  double t = 0.0;
  const auto one_step = [&] {
    integrator.step_enclosed(predictor, t, kDt, lower, upper, tube_lower, tube_upper);
    benchmark::DoNotOptimize(lower.data());
    benchmark::DoNotOptimize(upper.data());
    benchmark::DoNotOptimize(tube_lower.data());
    benchmark::DoNotOptimize(tube_upper.data());
    benchmark::ClobberMemory();
    if (++k == kResetPeriod) {
      k = 0;
      t = 0.0;
      lower = tc.x0.lower;
      upper = tc.x0.upper;
    } else {
      t += kDt;
    }
  };
  // Warm-up: the first step builds the enclosure of Phi(dt).
  const std::uint64_t first = count_allocations(one_step);
  const std::uint64_t allocations = count_allocations([&] {
    for (int s = 0; s < kAllocSteps; ++s) one_step();
  });
  if (!lower.allFinite() || !upper.allFinite()) state.SkipWithError("non-finite bounds");
  for (auto _ : state) one_step();
  state.counters["first_step_allocs"] = static_cast<double>(first);
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / kAllocSteps;
  state.counters["n"] = static_cast<double>(n);
}

/// Euler and guaranteed steps of the same predictor in alternating 200-step chunks.
void BM_PairedGuaranteedEuler(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input,
                                             aggregation_arg(state.range(2)));
  const Eigen::Index n = predictor.dimension();
  lpvbox::EulerIntegrator euler(n);
  lpvbox::GuaranteedIntegrator guaranteed(n);
  Eigen::VectorXd el = tc.x0.lower, eu = tc.x0.upper;
  Eigen::VectorXd gl = tc.x0.lower, gu = tc.x0.upper, tl(n), tu(n);
  guaranteed.step_enclosed(predictor, 0.0, kDt, gl, gu, tl, tu);  // warm-up: builds Phi
  gl = tc.x0.lower;
  gu = tc.x0.upper;
  double euler_ns = 0.0, guaranteed_ns = 0.0;
  std::int64_t chunks = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kResetPeriod; ++k) {
      euler.step(predictor, k * kDt, kDt, el, eu);
      benchmark::DoNotOptimize(el.data());
      benchmark::DoNotOptimize(eu.data());
      benchmark::ClobberMemory();
    }
    const auto t1 = Clock::now();
    for (int k = 0; k < kResetPeriod; ++k) {
      guaranteed.step_enclosed(predictor, k * kDt, kDt, gl, gu, tl, tu);
      benchmark::DoNotOptimize(gl.data());
      benchmark::DoNotOptimize(gu.data());
      benchmark::DoNotOptimize(tl.data());
      benchmark::DoNotOptimize(tu.data());
      benchmark::ClobberMemory();
    }
    const auto t2 = Clock::now();
    euler_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    guaranteed_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
    ++chunks;
    el = tc.x0.lower;
    eu = tc.x0.upper;
    gl = tc.x0.lower;
    gu = tc.x0.upper;
  }
  const double steps = static_cast<double>(chunks) * kResetPeriod;
  state.counters["euler_ns"] = euler_ns / steps;
  state.counters["guaranteed_ns"] = guaranteed_ns / steps;
  state.counters["ratio"] = guaranteed_ns / euler_ns;
}

// ---------------------------------------------------------------------------------------------
// The plain-loop reference.

/// The polytopic predictor's data and the state as plain column-major arrays. Everything lives in
/// one block, each array on its own 64-byte boundary, so that the reference's timing does not
/// depend on where the heap happens to put separate allocations (with separate std::vectors,
/// n = 4 timings differed by up to ~50% from one system to the next for identical work).
class ReferenceSystem {
 public:
  ReferenceSystem(const lpvbox::PolytopicPredictor& predictor, const TestCase& tc)
      : n(static_cast<std::size_t>(predictor.dimension())) {
    const std::size_t matrix = padded(n * n), vector = padded(n);
    storage_.assign(3 * matrix + 8 * vector + 8, 0.0);
    double* p = storage_.data();
    while (reinterpret_cast<std::uintptr_t>(p) % 64 != 0) ++p;
    const auto take = [&p](std::size_t size) {
      double* q = p;
      p += size;
      return q;
    };
    A0 = take(matrix);
    delta_plus = take(matrix);
    delta_minus = take(matrix);
    input_lower = take(vector);
    input_upper = take(vector);
    x0_lower = take(vector);
    x0_upper = take(vector);
    lower = take(vector);
    upper = take(vector);
    lower_rate = take(vector);
    upper_rate = take(vector);
    const auto copy = [](const Eigen::MatrixXd& M, double* out) {
      std::copy(M.data(), M.data() + M.size(), out);  // Eigen is column-major
    };
    copy(predictor.metzler_part(), A0);
    copy(tc.dynamics.delta_plus(), delta_plus);
    copy(tc.dynamics.delta_minus(), delta_minus);
    copy(tc.x0.lower, x0_lower);
    copy(tc.x0.upper, x0_upper);
    copy(tc.x0.lower, lower);
    copy(tc.x0.upper, upper);
    // Constant d in [lo, hi]: B^+ lo - B^- hi <= B d <= B^+ hi - B^- lo (eq. Interval1).
    const lpvbox::Box d = tc.input.at(0.0);
    for (Eigen::Index i = 0; i < predictor.dimension(); ++i) {
      double lo = 0.0, hi = 0.0;
      for (Eigen::Index j = 0; j < tc.B.cols(); ++j) {
        const double b = tc.B(i, j), bp = std::max(b, 0.0), bm = std::max(-b, 0.0);
        lo += bp * d.lower(j) - bm * d.upper(j);
        hi += bp * d.upper(j) - bm * d.lower(j);
      }
      input_lower[i] = lo;
      input_upper[i] = hi;
    }
  }
  ReferenceSystem(const ReferenceSystem&) = delete;
  ReferenceSystem& operator=(const ReferenceSystem&) = delete;

  void reset() {
    std::copy(x0_lower, x0_lower + n, lower);
    std::copy(x0_upper, x0_upper + n, upper);
  }

  std::size_t n;
  double *A0, *delta_plus, *delta_minus, *input_lower, *input_upper;  // n x n, n
  double *x0_lower, *x0_upper, *lower, *upper, *lower_rate, *upper_rate;  // n

 private:
  static std::size_t padded(std::size_t size) { return (size + 7) / 8 * 8; }
  std::vector<double> storage_;
};

/// One Euler step of eq. (IP_main) for a Metzler A0, the six matrix-vector products fused
/// column by column (one pass over the matrices, as the library does), as plain loops.
[[gnu::noinline]] void reference_step(std::size_t n, const double* __restrict a0,
                                      const double* __restrict dp, const double* __restrict dm,
                                      const double* __restrict input_lower,
                                      const double* __restrict input_upper, double dt,
                                      double* __restrict lower, double* __restrict upper,
                                      double* __restrict lower_rate,
                                      double* __restrict upper_rate) {
  for (std::size_t i = 0; i < n; ++i) {
    lower_rate[i] = input_lower[i];
    upper_rate[i] = input_upper[i];
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double xl = lower[j], xu = upper[j];
    const double xl_minus = std::max(-xl, 0.0), xu_plus = std::max(xu, 0.0);
    const double* __restrict a = a0 + j * n;
    const double* __restrict p = dp + j * n;
    const double* __restrict m = dm + j * n;
    for (std::size_t i = 0; i < n; ++i) {
      lower_rate[i] += xl * a[i] - xl_minus * p[i] - xu_plus * m[i];
      upper_rate[i] += xu * a[i] + xu_plus * p[i] + xl_minus * m[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    lower[i] += dt * lower_rate[i];
    upper[i] += dt * upper_rate[i];
  }
}

void reference_step(ReferenceSystem& r, double dt) {
  reference_step(r.n, r.A0, r.delta_plus, r.delta_minus, r.input_lower, r.input_upper, dt,
                 r.lower, r.upper, r.lower_rate, r.upper_rate);
}

void BM_ReferenceStep(benchmark::State& state) {
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
  ReferenceSystem r(predictor, tc);
  int k = 0;
  const auto one_step = [&] {
    reference_step(r, kDt);
    benchmark::DoNotOptimize(r.lower);
    benchmark::DoNotOptimize(r.upper);
    benchmark::ClobberMemory();
    if (++k == kResetPeriod) {
      k = 0;
      r.reset();
    }
  };
  const std::uint64_t allocations = count_allocations([&] {
    for (int s = 0; s < kAllocSteps; ++s) one_step();
  });
  for (auto _ : state) one_step();
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / kAllocSteps;
  state.counters["n"] = static_cast<double>(r.n);
}

/// The ratio polytopic step / reference step measured in alternation: each iteration times a
/// chunk of library steps and then a chunk of reference steps on the same system, so that slow
/// drifts of a shared machine (other jobs, the host) affect both sides alike. Counters:
/// polytopic_ns, reference_ns (per step, wall clock) and their ratio.
void BM_PairedRatio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  constexpr int kChunk = kResetPeriod;  // one horizon per chunk, then a reset
  const TestCase tc = make_case(state.range(0), state.range(1));
  const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
  ReferenceSystem r(predictor, tc);
  lpvbox::EulerIntegrator integrator(predictor.dimension());
  Eigen::VectorXd lower = tc.x0.lower, upper = tc.x0.upper;
  double library_ns = 0.0, reference_ns = 0.0;
  std::int64_t chunks = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kChunk; ++k) {
      integrator.step(predictor, k * kDt, kDt, lower, upper);
      benchmark::DoNotOptimize(lower.data());
      benchmark::DoNotOptimize(upper.data());
      benchmark::ClobberMemory();
    }
    const auto t1 = Clock::now();
    for (int k = 0; k < kChunk; ++k) {
      reference_step(r, kDt);
      benchmark::DoNotOptimize(r.lower);
      benchmark::DoNotOptimize(r.upper);
      benchmark::ClobberMemory();
    }
    const auto t2 = Clock::now();
    library_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    reference_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
    ++chunks;
    lower = tc.x0.lower;
    upper = tc.x0.upper;
    r.reset();
  }
  const double steps = static_cast<double>(chunks) * kChunk;
  state.counters["polytopic_ns"] = library_ns / steps;
  state.counters["reference_ns"] = reference_ns / steps;
  state.counters["ratio"] = library_ns / reference_ns;
}

// ---------------------------------------------------------------------------------------------
// The 2 s horizon (200 steps at dt = 0.01), n = 4, 8 vertices.

constexpr Eigen::Index kHorizonN = 4;
constexpr Eigen::Index kHorizonVertices = 8;
constexpr double kHorizon = 2.0;

lpvbox::LpvSystem make_horizon_system() {
  TestCase tc = make_case(kHorizonN, kHorizonVertices);
  lpvbox::LpvSystem system(std::move(tc.dynamics), std::move(tc.B), std::move(tc.input),
                           std::move(tc.x0));
  system.dt = kDt;
  system.horizon = kHorizon;
  return system;
}

lpvbox::PredictionOptions horizon_options(lpvbox::Method method) {
  lpvbox::PredictionOptions options;
  options.method = method;
  options.integrator = lpvbox::IntegratorKind::euler;
  options.dt = kDt;
  options.horizon = kHorizon;
  return options;
}

/// 200-step horizons through predict() with `options`: time, heap allocations per call.
void run_predict(benchmark::State& state, const lpvbox::PredictionOptions& options) {
  const lpvbox::LpvSystem system = make_horizon_system();
  {
    const lpvbox::Prediction p = lpvbox::predict(system, options);
    if (p.steps() != 200) state.SkipWithError("expected 200 steps");
  }
  const std::uint64_t allocations = count_allocations([&] {
    lpvbox::Prediction p = lpvbox::predict(system, options);
    benchmark::DoNotOptimize(p.lower.data());
  });
  for (auto _ : state) {
    lpvbox::Prediction p = lpvbox::predict(system, options);
    benchmark::DoNotOptimize(p.lower.data());
    benchmark::DoNotOptimize(p.upper.data());
    benchmark::ClobberMemory();
  }
  state.counters["allocs_per_call"] = static_cast<double>(allocations);
  state.counters["steps"] = 200;
}

void BM_HorizonPredictNovel(benchmark::State& state) {
  run_predict(state, horizon_options(lpvbox::Method::novel));
}
void BM_HorizonPredictNaive(benchmark::State& state) {
  run_predict(state, horizon_options(lpvbox::Method::naive));
}

/// predict(), novel method, with the given integrator and aggregation (range(0)).
void run_predict_with(benchmark::State& state, lpvbox::IntegratorKind integrator) {
  lpvbox::PredictionOptions options = horizon_options(lpvbox::Method::novel);
  options.integrator = integrator;
  options.aggregation = aggregation_arg(state.range(0));
  run_predict(state, options);
}

void BM_HorizonPredictGuaranteed(benchmark::State& state) {
  run_predict_with(state, lpvbox::IntegratorKind::guaranteed);
}
void BM_HorizonPredictEulerAgg(benchmark::State& state) {
  run_predict_with(state, lpvbox::IntegratorKind::euler);
}

/// 200 EulerIntegrator::step calls from x0 with a prebuilt predictor and integrator; nothing
/// stored. `store` = true also copies each step into preallocated (K+1) x n arrays, as
/// predict()'s integrate() does.
void run_step_loop(benchmark::State& state, const lpvbox::IntervalPredictor& predictor,
                   const lpvbox::Box& x0, bool store) {
  const Eigen::Index n = predictor.dimension();
  lpvbox::EulerIntegrator integrator(n);
  Eigen::VectorXd lower(n), upper(n);
  lpvbox::TimeSeries lower_series(201, n), upper_series(201, n);
  const auto horizon = [&] {
    lower = x0.lower;
    upper = x0.upper;
    if (store) {
      lower_series.row(0) = lower.transpose();
      upper_series.row(0) = upper.transpose();
    }
    for (Eigen::Index k = 0; k < 200; ++k) {
      integrator.step(predictor, static_cast<double>(k) * kDt, kDt, lower, upper);
      if (store) {
        lower_series.row(k + 1) = lower.transpose();
        upper_series.row(k + 1) = upper.transpose();
      }
    }
    benchmark::DoNotOptimize(lower.data());
    benchmark::DoNotOptimize(upper.data());
    benchmark::DoNotOptimize(lower_series.data());
    benchmark::DoNotOptimize(upper_series.data());
    benchmark::ClobberMemory();
  };
  const std::uint64_t allocations = count_allocations(horizon);
  for (auto _ : state) horizon();
  state.counters["allocs_per_call"] = static_cast<double>(allocations);
  state.counters["steps"] = 200;
}

void BM_HorizonStepLoopNovel(benchmark::State& state) {
  const lpvbox::LpvSystem system = make_horizon_system();
  const lpvbox::PolytopicPredictor predictor(system.dynamics(), system.B(), system.input());
  run_step_loop(state, predictor, system.x0(), state.range(0) != 0);
}

void BM_HorizonStepLoopNaive(benchmark::State& state) {
  const lpvbox::LpvSystem system = make_horizon_system();
  const lpvbox::NaivePredictor predictor(system.dynamics().hull(), system.B(), system.input());
  run_step_loop(state, predictor, system.x0(), state.range(0) != 0);
}

/// predict()'s set-up for the novel method on its own: the choice of the change of
/// coordinates (identity here: A0 is Metzler, but it still runs an SVD and an eigensolver).
void BM_HorizonSetupTransform(benchmark::State& state) {
  const lpvbox::LpvSystem system = make_horizon_system();
  const std::uint64_t allocations = count_allocations([&] {
    auto t = lpvbox::choose_metzler_transform(system.dynamics().A0());
    benchmark::DoNotOptimize(t.S.data());
  });
  for (auto _ : state) {
    lpvbox::MetzlerTransform t = lpvbox::choose_metzler_transform(system.dynamics().A0());
    benchmark::DoNotOptimize(t.S.data());
    benchmark::ClobberMemory();
  }
  state.counters["allocs_per_call"] = static_cast<double>(allocations);
}

/// predict()'s set-up on its own: building the PolytopicPredictor and the EulerIntegrator.
void BM_HorizonSetupPredictor(benchmark::State& state) {
  const lpvbox::LpvSystem system = make_horizon_system();
  const auto build = [&] {
    const lpvbox::PolytopicPredictor predictor(system.dynamics(), system.B(), system.input());
    lpvbox::EulerIntegrator integrator(predictor.dimension());
    benchmark::DoNotOptimize(&predictor);
    benchmark::DoNotOptimize(&integrator);
    benchmark::ClobberMemory();
  };
  const std::uint64_t allocations = count_allocations(build);
  for (auto _ : state) build();
  state.counters["allocs_per_call"] = static_cast<double>(allocations);
}

// ---------------------------------------------------------------------------------------------

const std::vector<std::int64_t> kDimensions{1, 2, 4, 8, 16, 32};
const std::vector<std::int64_t> kVertexCounts{1, 4, 8, 16};

BENCHMARK(BM_PolytopicStep)->ArgsProduct({kDimensions, kVertexCounts})->ArgNames({"n", "vertices"});
BENCHMARK(BM_NaiveStep)->ArgsProduct({kDimensions, kVertexCounts})->ArgNames({"n", "vertices"});
BENCHMARK(BM_ReferenceStep)->ArgsProduct({kDimensions, kVertexCounts})->ArgNames({"n", "vertices"});
BENCHMARK(BM_PolytopicDerivative)->ArgsProduct({kDimensions, {8}})->ArgNames({"n", "vertices"});
BENCHMARK(BM_PairedRatio)->ArgsProduct({kDimensions, {8}})->ArgNames({"n", "vertices"});
BENCHMARK(BM_PolytopicStepSplit)->Args({4, 8})->ArgNames({"n", "vertices"});
BENCHMARK(BM_HorizonPredictNovel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonPredictNaive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonStepLoopNovel)->Arg(0)->Arg(1)->ArgName("store")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonStepLoopNaive)->Arg(0)->Arg(1)->ArgName("store")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonSetupTransform)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonSetupPredictor)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AggregationEulerStep)
    ->ArgsProduct({kDimensions, kVertexCounts, {0, 1, 2}})
    ->ArgNames({"n", "vertices", "aggregation"});
BENCHMARK(BM_GuaranteedStep)
    ->ArgsProduct({kDimensions, kVertexCounts, {0, 1, 2}})
    ->ArgNames({"n", "vertices", "aggregation"});
BENCHMARK(BM_PairedGuaranteedEuler)
    ->ArgsProduct({kDimensions, {8}, {0, 1, 2}})
    ->ArgNames({"n", "vertices", "aggregation"});
BENCHMARK(BM_HorizonPredictGuaranteed)->DenseRange(0, 2)->ArgName("aggregation")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HorizonPredictEulerAgg)->DenseRange(0, 2)->ArgName("aggregation")->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// Self-checks run before the benchmarks.

/// The allocation hook sees malloc, operator new and Eigen's allocations.
bool check_allocation_hook() {
  const std::uint64_t by_malloc = count_allocations([] {
    void* p = std::malloc(64);
    benchmark::DoNotOptimize(p);
    std::free(p);
  });
  const std::uint64_t by_new = count_allocations([] {
    auto* p = new double[16];
    benchmark::DoNotOptimize(p);
    delete[] p;
  });
  const std::uint64_t by_eigen = count_allocations([] {
    Eigen::VectorXd v(16);
    benchmark::DoNotOptimize(v.data());
  });
  if (by_malloc != 1 || by_new != 1 || by_eigen != 1) {
    std::fprintf(stderr,
                 "allocation hook broken: malloc %llu, new %llu, Eigen %llu (expected 1 each)\n",
                 static_cast<unsigned long long>(by_malloc),
                 static_cast<unsigned long long>(by_new),
                 static_cast<unsigned long long>(by_eigen));
    return false;
  }
  return true;
}

/// The reference computes the same steps as the library (every n, 8 vertices, 200 steps).
bool check_reference() {
  for (const std::int64_t n : kDimensions) {
    const TestCase tc = make_case(n, 8);
    const lpvbox::PolytopicPredictor predictor(tc.dynamics, tc.B, tc.input);
    ReferenceSystem r(predictor, tc);
    lpvbox::EulerIntegrator integrator(n);
    Eigen::VectorXd lower = tc.x0.lower, upper = tc.x0.upper;
    for (int k = 0; k < kResetPeriod; ++k) {
      integrator.step(predictor, k * kDt, kDt, lower, upper);
      reference_step(r, kDt);
    }
    const Eigen::Map<const Eigen::VectorXd> ref_lower(r.lower, n), ref_upper(r.upper, n);
    const double error = std::max((lower - ref_lower).cwiseAbs().maxCoeff(),
                                  (upper - ref_upper).cwiseAbs().maxCoeff());
    const double scale = std::max(1.0, std::max(lower.cwiseAbs().maxCoeff(),
                                                 upper.cwiseAbs().maxCoeff()));
    if (!(error <= 1e-12 * scale)) {
      std::fprintf(stderr, "reference differs from the library for n = %lld: %g\n",
                   static_cast<long long>(n), error);
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (!check_allocation_hook() || !check_reference()) return 1;
  benchmark::AddCustomContext("allocation_hook", "malloc interposition, self-test passed");
  benchmark::AddCustomContext("reference_check", "matches EulerIntegrator::step to 1e-12");
  benchmark::AddCustomContext("seed", std::to_string(kSeed));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
