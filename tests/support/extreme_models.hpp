#pragma once
// Random valid models whose entries mix ordinary values, zeros and extreme magnitudes
// (1e-300 ... 1e300), as in issue 24, and the outcome of predict (novel and naive, both
// integrators) and certify on each. Shared by tests/test_extreme_models.cpp (a few hundred
// models) and bench/measure_extreme_models.cpp (10 000). Header-only.
//
// The draws are portable: only std::mt19937_64's raw output (fixed by the standard) is used, not
// the standard distributions (whose algorithms differ between standard libraries).

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <random>
#include <string>

namespace lpvbox::testing {

/// JSON texts of random models of 1-4 states in the polytope, interval and affine forms.
class ExtremeModelGenerator {
 public:
  explicit ExtremeModelGenerator(std::uint64_t seed) : engine_(seed) {}

  std::string next() {
    const int n = 1 + below(4);
    std::string text = "{\"dynamics\": ";
    switch (below(3)) {
      case 0: {
        text += "{\"A0\": " + matrix(n, n) + ", \"vertices\": [";
        const int count = 1 + below(3);
        for (int v = 0; v < count; ++v) text += (v ? ", " : "") + matrix(n, n);
        text += "]}";
        break;
      }
      case 1: {  // lower <= upper entrywise
        std::string lower = "[", upper = "[";
        for (int i = 0; i < n; ++i) {
          lower += i ? ", [" : "[";
          upper += i ? ", [" : "[";
          for (int j = 0; j < n; ++j) {
            const double a = entry(), b = entry();
            lower += (j ? ", " : "") + number(std::fmin(a, b));
            upper += (j ? ", " : "") + number(std::fmax(a, b));
          }
          lower += "]";
          upper += "]";
        }
        text += "{\"lower\": " + lower + "], \"upper\": " + upper + "]}";
        break;
      }
      default: {
        const double a = entry(), b = entry();
        text += "{\"affine\": {\"A\": " + matrix(n, n) + ", \"terms\": [{\"param\": \"p\", " +
                "\"range\": [" + number(std::fmin(a, b)) + ", " + number(std::fmax(a, b)) +
                "], \"matrix\": " + matrix(n, n) + "}]}}";
        break;
      }
    }
    int m = n;
    if (below(10) < 3) {
      m = 1 + below(2);
      text += ", \"B\": " + matrix(n, m);
    }
    text += ", \"x0\": " + box(n);
    if (below(10) < 2) {
      text += ", \"input\": {\"t\": [0.0, 0.05], \"lower\": [";
      std::string upper;
      for (int s = 0; s < 2; ++s) {
        std::string lo = "[", hi = "[";
        for (int k = 0; k < m; ++k) {
          const double l = entry(0.05), w = std::fabs(entry(0.05));
          lo += (k ? ", " : "") + number(l);
          hi += (k ? ", " : "") + number(l + w);
        }
        text += (s ? ", " : "") + lo + "]";
        upper += (s ? ", " : "") + hi + "]";
      }
      text += "], \"upper\": [" + upper + "]}";
    } else {
      text += ", \"input\": " + box(m);
    }
    if (below(10) < 2) text += ", \"center\": " + vector(n);
    static constexpr std::array<double, 3> horizons{0.05, 0.2, 0.5};
    static constexpr std::array<double, 3> steps{0.01, 0.1, 0.5};
    text += ", \"horizon\": " + number(horizons[static_cast<std::size_t>(below(3))]) +
            ", \"dt\": " + number(steps[static_cast<std::size_t>(below(3))]) + "}";
    return text;
  }

 private:
  int below(int k) { return static_cast<int>(engine_() % static_cast<std::uint64_t>(k)); }
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)

  double entry(double extreme_share = 0.15) {
    static constexpr std::array<double, 6> extremes{1e-300, 1e-150, 1e-8, 1e8, 1e150, 1e300};
    const double r = uniform();
    if (r < 0.2) return 0.0;
    if (r < 0.2 + extreme_share) {
      const double sign = below(2) ? 1.0 : -1.0;
      return sign * extremes[static_cast<std::size_t>(below(6))];
    }
    return -3.0 + 6.0 * uniform();
  }
  static std::string number(double value) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
  }
  std::string vector(int n, double extreme_share = 0.05) {
    std::string text = "[";
    for (int i = 0; i < n; ++i) text += (i ? ", " : "") + number(entry(extreme_share));
    return text + "]";
  }
  std::string matrix(int rows, int cols) {
    std::string text = "[";
    for (int i = 0; i < rows; ++i) {
      text += i ? ", [" : "[";
      for (int j = 0; j < cols; ++j) text += (j ? ", " : "") + number(entry());
      text += "]";
    }
    return text + "]";
  }
  std::string box(int n) {
    std::string lower = "[", upper = "[";
    for (int i = 0; i < n; ++i) {
      const double l = entry(0.05), w = std::fabs(entry(0.05));
      lower += (i ? ", " : "") + number(l);
      upper += (i ? ", " : "") + number(l + w);
    }
    return "{\"lower\": " + lower + "], \"upper\": " + upper + "]}";
  }

  std::mt19937_64 engine_;
};

/// What one run ended in.
enum class Outcome {
  ordered,          ///< finite bounds with lower <= upper (predict), or a result (certify)
  input_error,      ///< InputError (exit 2)
  numerical_error,  ///< NumericalError (exit 3)
  inverted,         ///< returned bounds with lower > upper or NaN or infinity: a bug
  internal_error,   ///< InternalError (exit 4): a bug
  other_exception,  ///< anything else: a bug
};
inline constexpr int outcome_count = 6;
inline const char* to_string(Outcome o) {
  static constexpr std::array<const char*, outcome_count> names{
      "ordered bounds / result",       "InputError (exit 2)",    "NumericalError (exit 3)",
      "inverted or non-finite bounds", "InternalError (exit 4)", "other exception"};
  return names[static_cast<std::size_t>(o)];
}
inline bool is_bug(Outcome o) {
  return o == Outcome::inverted || o == Outcome::internal_error || o == Outcome::other_exception;
}

/// The runs made on each model: predict with each method and integrator, then certify.
inline constexpr int runs_per_model = 5;
inline const char* run_name(int run) {
  static constexpr std::array<const char*, runs_per_model> names{
      "novel/guaranteed", "novel/euler", "naive/guaranteed", "naive/euler", "certify"};
  return names[static_cast<std::size_t>(run)];
}

template <typename Run>
Outcome classify(Run&& run, std::string* message) {
  try {
    return run() ? Outcome::ordered : Outcome::inverted;
  } catch (const InputError& e) {
    *message = e.what();
    return Outcome::input_error;
  } catch (const NumericalError& e) {
    *message = e.what();
    return Outcome::numerical_error;
  } catch (const InternalError& e) {
    *message = e.what();
    return Outcome::internal_error;
  } catch (const std::exception& e) {
    *message = e.what();
    return Outcome::other_exception;
  }
}

/// Run `run` (0 .. runs_per_model - 1) on `system`; `message` receives the exception's text.
inline Outcome run_model(const LpvSystem& system, int run, std::string* message) {
  if (run == runs_per_model - 1) {
    return classify([&] { return (static_cast<void>(certify(system)), true); }, message);
  }
  PredictionOptions options;
  options.method = run < 2 ? Method::novel : Method::naive;
  options.integrator = run % 2 == 0 ? IntegratorKind::guaranteed : IntegratorKind::euler;
  return classify(
      [&] {
        const Prediction p = predict(system, options);
        const auto good = [](const TimeSeries& lo, const TimeSeries& hi) {
          return lo.allFinite() && hi.allFinite() && (lo.array() <= hi.array()).all();
        };
        return good(p.lower, p.upper) && (!p.tube_lower || good(*p.tube_lower, *p.tube_upper));
      },
      message);
}

}  // namespace lpvbox::testing
