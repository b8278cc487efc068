#pragma once
/// @file
/// Seeded random uncertain LPV systems for tests and benchmarks, all of which the novel predictor
/// can run: choose_metzler_transform succeeds and the predictor's symmetric mode stays Hurwitz
/// with the uncertainty included, so the bounds stay bounded.

#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lpvbox::validation {

/// Which kind of centre \f$A_0\f$.
enum class SystemFamily {
  metzler,              ///< Metzler and strictly diagonally dominant (hence Hurwitz)
  real_eigenvalues,     ///< \f$V D V^{-1}\f$, D negative diagonal, not Metzler (n >= 2)
  complex_eigenvalues,  ///< \f$V\,\mathrm{diag}([[a, b], [-b, a]], \dots)\,V^{-1}\f$ with
                        ///< \f$a + |b| < 0\f$ (the real-Jordan predictor is stable), n >= 2
  /// Lightly damped (issue 18): the same form with \f$|b| / |a|\f$ in [2, 10], so that no
  /// static change of coordinates is stable and the rotating one is chosen; n >= 2. The
  /// uncertainty uses at most half of the margin of the rotating predictor's block norms.
  /// Not in suite_spec (whose systems stay those of the static families).
  oscillatory,
};

std::string_view to_string(SystemFamily family);

/// What to draw.
struct RandomSystemSpec {
  SystemFamily family = SystemFamily::metzler;
  DynamicsForm form = DynamicsForm::polytope;
  Eigen::Index dimension = 2;       ///< n, 1 to 8 (complex_eigenvalues and real_eigenvalues: >= 2)
  bool time_varying_input = false;  ///< piecewise-linear input bounds with several samples
};

/// A random system of the given kind, a deterministic function of (spec, seed) (std::mt19937_64,
/// portable draws).
///
/// The centre \f$A_0\f$ has spectral abscissa at most -0.5; the uncertainty (vertices
/// \f$\Delta A_i\f$, affine terms, or the interval box) is scaled down until, in the coordinates
/// chosen by choose_metzler_transform (static candidates only, except for `oscillatory`), the symmetric mode
/// \f$M + N + \Delta A_+ + \Delta A_-\f$ of the predictor has abscissa at most half that of
/// \f$M + N\f$: the uncertainty uses at most half of the stability margin. The input matrix B,
/// the input bounds (some components known exactly), the initial box (some widths zero) and
/// the centre \f$x_c\f$ are random too; horizon in [1, 2] s, dt in {0.01, 0.02, 0.05} s.
/// @throws InputError for a dimension outside 1..8 (or 1 for a non-Metzler family).
LpvSystem random_system(const RandomSystemSpec& spec, std::uint64_t seed);

/// The `index`-th spec of a suite that cycles through every family, every form, n = 1..8 and
/// constant / time-varying input bounds: any 18 consecutive indices cover every (family, form,
/// kind of input bounds), and n meets every family.
RandomSystemSpec suite_spec(std::size_t index);

/// The `index`-th spec of the generic family of issue 23 (bench/measure_generic, its tests and
/// bench/compare_commits): suite_spec's family, form and kind of input bounds, with
/// \f$n = 2 + (\mathrm{index} \bmod 7)\f$ for every family (n = 1 has no non-Metzler centre).
RandomSystemSpec generic_spec(std::size_t index);

/// System `index` of the generic family: random_system(generic_spec(index), first_seed + index)
/// over a 3 s horizon, long enough for a non-Metzler centre's over-approximation to show.
LpvSystem generic_system(std::size_t index, std::uint64_t first_seed = 23000);

}  // namespace lpvbox::validation
