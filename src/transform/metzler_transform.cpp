#include <lpvbox/errors.hpp>
#include <lpvbox/transform/metzler_split.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include "../numerical_checks.hpp"
#include "../numerics/condition_number.hpp"
#include "../numerics/format_number.hpp"
#include "../numerics/spectral_abscissa.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <vector>

namespace lpvbox {
namespace {

using Complex = std::complex<double>;

/// The candidate, or why it does not apply.
struct Candidate {
  std::optional<MetzlerTransform> transform;
  std::string reason;
  std::vector<Eigen::Index> block_sizes = {};  // spectral: 1 per real eigenvalue, 2 per pair
};

/// Splits S^-1 A0 S = M - N and fills the derived fields.
MetzlerTransform finish(TransformMethod method, Eigen::MatrixXd S, Eigen::MatrixXd S_inverse,
                        const Eigen::MatrixXd& A0) {
  MetzlerTransform t;
  t.method = method;
  t.transformed_A0 = method == TransformMethod::identity || method == TransformMethod::split
                         ? A0
                         : Eigen::MatrixXd(S_inverse * A0 * S);
  t.S = std::move(S);
  t.S_inverse = std::move(S_inverse);
  MetzlerSplit split(t.transformed_A0);
  t.metzler_part = std::move(split.metzler_part);
  t.remainder = std::move(split.remainder);
  // cond(I) = 1: no SVD when the coordinates are kept (keeps predict() cheap for Metzler A0).
  t.condition_number = t.S.isIdentity(0.0) ? 1.0 : detail::condition_number(t.S);
  t.symmetric_mode_abscissa = detail::spectral_abscissa(t.metzler_part + t.remainder);
  return t;
}

bool is_real(const Complex& lambda, double tolerance) {
  return std::abs(lambda.imag()) <= tolerance * std::max(1.0, std::abs(lambda));
}

/// A0's eigenvalues and eigenvectors, shared by its spectral candidates (eigen, real Jordan,
/// rotating): one decomposition per A0 instead of one per candidate.
struct Spectrum {
  bool solved = false;
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd V;
};

Spectrum spectrum_of(const Eigen::MatrixXd& A0) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A0);
  if (solver.info() != Eigen::Success) return {};
  return {true, solver.eigenvalues(), solver.eigenvectors()};
}

/// Columns of S from the eigenvectors of A0: a real eigenvector for each real eigenvalue, and
/// (Re v, Im v) for each pair a +- ib (b > 0), which gives the real block [[a, b], [-b, a]].
/// With `common_scale` (the rotating candidate) the two columns of a pair share one scale,
/// (Re v, Im v) / |v|, which makes the block exactly [[a, b], [-b, a]]: scaled apart (the
/// static real Jordan candidate) it is [[a, b beta], [-b / beta, a]], beta = |Im v| / |Re v|.
Candidate spectral_candidate(const Eigen::MatrixXd& A0, const Spectrum& spectrum,
                             TransformMethod method, const TransformOptions& options,
                             bool common_scale = false) {
  const Eigen::Index n = A0.rows();
  if (!spectrum.solved) return {std::nullopt, "the eigenvalue solver failed"};
  const Eigen::VectorXcd& lambda = spectrum.lambda;
  const Eigen::MatrixXcd& V = spectrum.V;

  // Order: by decreasing real part, then by imaginary part, so that S is deterministic.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    if (lambda(a).real() != lambda(b).real()) return lambda(a).real() > lambda(b).real();
    return lambda(a).imag() > lambda(b).imag();
  });

  const bool all_real = std::all_of(lambda.begin(), lambda.end(),
                                    [&](const Complex& l) { return is_real(l, options.tolerance); });
  if (method == TransformMethod::eigen && !all_real) {
    return {std::nullopt, "A0 has complex eigenvalues (use the real Jordan form)"};
  }
  if (method == TransformMethod::real_jordan && all_real) {
    return {std::nullopt, "A0 has only real eigenvalues (the eigenvector basis applies)"};
  }

  Eigen::MatrixXd S(n, n);
  Eigen::Index column = 0;
  std::vector<Eigen::Index> sizes;
  for (const Eigen::Index i : order) {
    if (is_real(lambda(i), options.tolerance)) {
      S.col(column++) = V.col(i).real().normalized();
      sizes.push_back(1);
    } else if (lambda(i).imag() > 0.0) {
      sizes.push_back(2);
      // Rotate v by a phase so that Re v is orthogonal to Im v (v^T v real): this leaves the
      // block unchanged and keeps S as well conditioned as the pair allows.
      Eigen::VectorXcd v = V.col(i);
      const Complex vv = v.transpose() * v;
      v *= std::polar(1.0, -0.5 * std::arg(vv));
      if (common_scale) {
        const double scale = v.norm();
        S.col(column++) = v.real() / scale;
        S.col(column++) = v.imag() / scale;
      } else {
        S.col(column++) = v.real().normalized();
        S.col(column++) = v.imag().normalized();
      }
    }
  }
  if (column != n) return {std::nullopt, "the eigenvalues of A0 are not in conjugate pairs"};
  const double cond = detail::condition_number(S);
  if (!(cond <= options.max_condition_number)) {
    return {std::nullopt, "its basis S is ill-conditioned (cond(S) = " + detail::format_4g(cond) +
                              " > " + detail::format_4g(options.max_condition_number) +
                              "): A0 is defective or nearly so"};
  }
  Eigen::MatrixXd S_inverse = S.partialPivLu().inverse();
  return {finish(method, std::move(S), std::move(S_inverse), A0), {}, std::move(sizes)};
}

/// The real Schur basis S = U G: A0 = U T U^T (Eigen's RealSchur), G block diagonal, I on the
/// real eigenvalues and, on each 2x2 block of a pair, the block's own (Re v, Im v) (phase chosen
/// as in spectral_candidate), which makes it [[a, b], [-b, a]] and leaves T block triangular.
Candidate schur_candidate(const Eigen::MatrixXd& A0, const TransformOptions& options) {
  const Eigen::Index n = A0.rows();
  const Eigen::RealSchur<Eigen::MatrixXd> schur(A0);
  if (schur.info() != Eigen::Success) return {std::nullopt, "the real Schur decomposition failed"};
  const Eigen::MatrixXd& T = schur.matrixT();
  Eigen::MatrixXd G = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    if (T(i + 1, i) == 0.0) continue;
    const Eigen::EigenSolver<Eigen::Matrix2d> block(T.block<2, 2>(i, i));
    if (block.info() != Eigen::Success) return {std::nullopt, "a 2x2 block's eigenvalues failed"};
    const Eigen::Index k = block.eigenvalues()(0).imag() > 0.0 ? 0 : 1;
    if (block.eigenvalues()(k).imag() > 0.0) {
      Eigen::Vector2cd v = block.eigenvectors().col(k);
      const Complex vv = v.transpose() * v;
      v *= std::polar(1.0, -0.5 * std::arg(vv));
      const double scale = v.norm();
      G.block<2, 1>(i, i) = v.real() / scale;
      G.block<2, 1>(i, i + 1) = v.imag() / scale;
    }
    ++i;  // the block's second row
  }
  Eigen::MatrixXd S = schur.matrixU() * G;
  const double cond = detail::condition_number(S);
  if (!(cond <= options.max_condition_number)) {
    return {std::nullopt,
            "its basis S is ill-conditioned (cond(S) = " + detail::format_4g(cond) + ")"};
  }
  Eigen::MatrixXd S_inverse = S.partialPivLu().inverse();
  return {finish(TransformMethod::schur, std::move(S), std::move(S_inverse), A0), {}};
}

/// The rotating candidate from the real Jordan one: the frame read off S^-1 A0 S (the block
/// [[a, b], [-b, a]] of each pair, up to rounding), its D as the linear part.
Candidate rotating_candidate(const Eigen::MatrixXd& A0, const Spectrum& spectrum,
                             const TransformOptions& options) {
  Candidate c = spectral_candidate(A0, spectrum, TransformMethod::real_jordan, options,
                                   /*common_scale=*/true);
  if (!c.transform) return c;
  MetzlerTransform& t = *c.transform;
  const Eigen::MatrixXd& T = t.transformed_A0;
  std::vector<RotatingBlock> blocks;
  Eigen::Index first = 0;
  for (const Eigen::Index size : c.block_sizes) {
    RotatingBlock b;
    b.first = first;
    b.size = size;
    if (size == 1) {
      b.real_part = T(first, first);
    } else {
      b.real_part = 0.5 * (T(first, first) + T(first + 1, first + 1));
      b.frequency = 0.5 * (T(first, first + 1) - T(first + 1, first));
      if (!(b.frequency > 0.0) || !std::isfinite(b.frequency)) {
        return {std::nullopt, "a pair's rotation frequency is not a positive number", {}};
      }
    }
    if (!std::isfinite(b.real_part)) return {std::nullopt, "its computation overflows", {}};
    blocks.push_back(b);
    first += size;
  }
  t.method = TransformMethod::rotating;
  t.frame = RotatingFrame(A0.rows(), std::move(blocks));
  t.metzler_part = t.frame.real_parts();
  t.remainder = Eigen::MatrixXd::Zero(A0.rows(), A0.rows());
  t.symmetric_mode_abscissa = t.frame.abscissa();
  return c;
}

/// Every candidate of one A0, each built on first use and kept: choosing the transform and
/// listing the further bases of Coordinates::intersect ask for the same ones.
class Candidates {
 public:
  Candidates(const Eigen::MatrixXd& A0, const TransformOptions& options)
      : A0_(A0), options_(options) {}

  const Candidate& get(TransformMethod method) {
    std::optional<Candidate>& slot = built_[static_cast<std::size_t>(method)];
    if (!slot) slot = build(method);
    return *slot;
  }
  const Eigen::MatrixXd& A0() const { return A0_; }
  const TransformOptions& options() const { return options_; }

 private:
  Candidate build(TransformMethod method) {
    const Eigen::Index n = A0_.rows();
    switch (method) {
      case TransformMethod::identity:
        if (!is_metzler(A0_)) return {std::nullopt, "A0 is not Metzler"};
        [[fallthrough]];
      case TransformMethod::split:
        return {
            finish(method, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(n, n), A0_),
            {}};
      case TransformMethod::eigen:
      case TransformMethod::real_jordan:
        return spectral_candidate(A0_, spectrum(), method, options_);
      case TransformMethod::rotating:
        return rotating_candidate(A0_, spectrum(), options_);
      case TransformMethod::schur:
        return schur_candidate(A0_, options_);
    }
    LPVBOX_DEMAND(false);
  }
  const Spectrum& spectrum() {
    if (!spectrum_) spectrum_ = spectrum_of(A0_);
    return *spectrum_;
  }

  const Eigen::MatrixXd& A0_;
  const TransformOptions& options_;
  std::array<std::optional<Candidate>, 6> built_;  // indexed by TransformMethod
  std::optional<Spectrum> spectrum_;
};

void require_valid(const Eigen::MatrixXd& A0) {
  if (A0.rows() == 0 || A0.rows() != A0.cols() || !A0.allFinite()) {
    throw InputError("A0: expected a finite non-empty square matrix, got " +
                     std::to_string(A0.rows()) + "x" + std::to_string(A0.cols()));
  }
}

}  // namespace

std::string_view to_string(TransformMethod method) {
  switch (method) {
    case TransformMethod::identity: return "identity";
    case TransformMethod::eigen: return "eigen";
    case TransformMethod::real_jordan: return "real-jordan";
    case TransformMethod::split: return "split";
    case TransformMethod::rotating: return "rotating";
    case TransformMethod::schur: return "schur";
  }
  return "unknown";
}

bool MetzlerTransform::changes_coordinates() const {
  return method == TransformMethod::eigen || method == TransformMethod::real_jordan ||
         method == TransformMethod::rotating || method == TransformMethod::schur;
}

UncertainDynamics MetzlerTransform::apply(const UncertainDynamics& dynamics) const {
  return changes_coordinates() ? dynamics.similarity(S, S_inverse) : dynamics;
}

bool MetzlerTransform::is_metzler() const {
  // S^-1 A0 S carries rounding residues of order eps |A0| off the diagonal (eigen method); the
  // predictor keeps them in N (sound), but they do not make A0 "non-Metzler" for a reader.
  const double scale = std::max(1.0, transformed_A0.cwiseAbs().maxCoeff());
  return remainder.size() == 0 || remainder.maxCoeff() <= 1e-12 * scale;
}

MetzlerTransform make_metzler_transform(const Eigen::MatrixXd& A0, TransformMethod method,
                                        const TransformOptions& options) {
  require_valid(A0);
  Candidates candidates(A0, options);
  const Candidate& c = candidates.get(method);
  if (!c.transform) {
    throw NumericalError("the " + std::string(to_string(method)) +
                         " change of coordinates does not apply: " + c.reason);
  }
  MetzlerTransform t = *c.transform;
  t.rationale = "requested explicitly";
  return t;
}

namespace {

/// choose_metzler_transform over a candidate set.
MetzlerTransform choose(Candidates& candidates) {
  const Eigen::MatrixXd& A0 = candidates.A0();
  const TransformOptions& options = candidates.options();
  if (is_metzler(A0)) {
    MetzlerTransform t = *candidates.get(TransformMethod::identity).transform;
    t.rationale = "A0 is Metzler: no change of coordinates is needed";
    return t;
  }
  std::vector<const MetzlerTransform*> applicable;  // into `candidates`
  std::string why_not;
  bool overflowed = false;  // then the size of A0's entries is the likely cause (issue 24)
  for (const TransformMethod method :
       {TransformMethod::split, TransformMethod::eigen, TransformMethod::real_jordan}) {
    const Candidate& c = candidates.get(method);
    const bool overflows = c.transform && !detail::is_finite(*c.transform);  // issue 24
    overflowed = overflowed || overflows;
    if (c.transform && !overflows) {
      applicable.push_back(&*c.transform);
    } else {
      why_not += "; " + std::string(to_string(method)) + ": " +
                 (overflows ? "its computation overflows (infinity or NaN)" : c.reason);
    }
  }
  // Hurwitz candidates: smallest cond(S) / |alpha| (the rule of choose_metzler_transform's doc).
  const MetzlerTransform* best = nullptr;
  double best_score = std::numeric_limits<double>::infinity();
  for (const MetzlerTransform* t : applicable) {
    if (t->symmetric_mode_abscissa < 0.0) {
      const double score = t->condition_number / -t->symmetric_mode_abscissa;
      if (score < best_score) {
        best_score = score;
        best = t;
      }
    }
  }
  // The rotating candidate: when no static one is Hurwitz, or when it is clearly more stable.
  if (options.time_varying) {
    const Candidate& rotating = candidates.get(TransformMethod::rotating);
    if (rotating.transform && detail::is_finite(*rotating.transform) &&
        rotating.transform->symmetric_mode_abscissa < 0.0) {
      MetzlerTransform t = *rotating.transform;
      const double score = t.condition_number / -t.symmetric_mode_abscissa;
      if (best == nullptr || 4.0 * score < best_score) {
        t.rationale =
            std::string(best == nullptr
                            ? "rotating: no static candidate has a Hurwitz symmetric mode"
                            : "rotating: clearly more stable than the best static "
                              "candidate (" +
                                  std::string(to_string(best->method)) +
                                  ", cond(S) / |alpha| = " + detail::format_4g(best_score) + ")") +
            "; the real Jordan basis turned with the pairs' frequencies has the centre D, "
            "abscissa alpha = " +
            detail::format_4g(t.symmetric_mode_abscissa) +
            " (cond(S) = " + detail::format_4g(t.condition_number) + ")";
        return t;
      }
    }
  }
  if (best != nullptr) {
    MetzlerTransform t = *best;
    t.rationale = std::string(to_string(t.method)) +
                  ": the stable candidate with the smallest cond(S) / |alpha| (cond(S) = " +
                  detail::format_4g(t.condition_number) +
                  ", alpha = " + detail::format_4g(t.symmetric_mode_abscissa) + ")";
    return t;
  }
  // None is Hurwitz: the least unstable S-based candidate, if any (A0 may itself be unstable).
  for (const MetzlerTransform* t : applicable) {
    if (t->method != TransformMethod::split &&
        (best == nullptr || t->symmetric_mode_abscissa < best->symmetric_mode_abscissa)) {
      best = t;
    }
  }
  if (best != nullptr) {
    MetzlerTransform t = *best;
    t.rationale = std::string(to_string(t.method)) +
                  ": no candidate has a Hurwitz symmetric mode; this one is the least unstable "
                  "(alpha = " +
                  detail::format_4g(t.symmetric_mode_abscissa) + "), so the prediction may diverge";
    return t;
  }
  if (applicable.empty()) {
    throw detail::ScaleError("no change of coordinates of A0 can be computed" + why_not,
                             "use PredictionOptions::method naive");
  }
  const double split_alpha = applicable.front()->symmetric_mode_abscissa;
  const std::string cause =
      "no change of coordinates makes A0 usable by the polytopic predictor: A0 is not Metzler" +
      why_not +
      "; and the direct split A0 = M - N is unstable (largest real eigenvalue of M + N = " +
      detail::format_4g(split_alpha) + ")";
  const std::string message =
      cause +
      ". What to try: give \"A0\" explicitly (beside \"affine\" or \"interval\") as a "
      "diagonalisable matrix with distinct eigenvalues inside the admissible set, or use "
      "PredictionOptions::method naive";
  // The size of A0's entries is the likely cause when a candidate overflowed, and also when A0
  // has an extreme entry: how the overflow shows (NaN eigenvectors, or an infinite cond(S))
  // differs between compilers and optimisation levels (issue 24).
  if (overflowed || !(A0.cwiseAbs().maxCoeff() < detail::extreme_magnitude)) {
    throw detail::ScaleError::with_message(message, cause);
  }
  throw NumericalError(message);
}

/// intersection_bases() without its first element, given that `chosen` is choose(candidates):
/// empty when the chosen one runs alone.
std::vector<MetzlerTransform> further_bases(Candidates& candidates,
                                            const MetzlerTransform& chosen) {
  const TransformOptions& options = candidates.options();
  std::vector<MetzlerTransform> bases;
  if (chosen.method == TransformMethod::identity || !(chosen.symmetric_mode_abscissa < 0.0)) {
    return bases;
  }
  for (const TransformMethod method :
       {TransformMethod::split, TransformMethod::eigen, TransformMethod::real_jordan,
        TransformMethod::schur, TransformMethod::rotating}) {
    if (method == chosen.method || (method == TransformMethod::rotating && !options.time_varying)) continue;
    // The Schur basis stands in for an eigenbasis that is missing or ill-conditioned (cond(S) >
    // 10): beside a well-conditioned one it adds nothing measurable (docs/benchmarks.md).
    const auto good_eigenbasis = [](const MetzlerTransform& t) {
      return (t.method == TransformMethod::eigen || t.method == TransformMethod::real_jordan) &&
             t.condition_number <= 10.0;
    };
    if (method == TransformMethod::schur &&
        (good_eigenbasis(chosen) || std::any_of(bases.begin(), bases.end(), good_eigenbasis))) {
      continue;
    }
    const Candidate& c = candidates.get(method);
    if (!c.transform || !detail::is_finite(*c.transform) ||
        !(c.transform->symmetric_mode_abscissa < 0.0)) {
      continue;
    }
    MetzlerTransform& t = bases.emplace_back(*c.transform);
    t.rationale = std::string(to_string(method)) +
                  ": a further stable basis, intersected with the chosen one "
                  "(alpha = " +
                  detail::format_4g(t.symmetric_mode_abscissa) +
                  ", cond(S) = " + detail::format_4g(t.condition_number) + ")";
  }
  // Beside the rotating basis, a further static real-Jordan one is left out: the same S, and
  // its centre's coupling |b| is what the rotation removes (abscissa max(a + |b|) against max a).
  // Over the 200 systems of measure_generic it set a bound of the intersection in 9 of 83 runs
  // and moved two widths at 3 s by less than 1 %, at a basis's cost (docs/benchmarks.md).
  const bool rotating = std::any_of(bases.begin(), bases.end(),
                                    [](const MetzlerTransform& t) { return t.is_time_varying(); });
  if (rotating) {
    std::erase_if(
        bases, [](const MetzlerTransform& t) { return t.method == TransformMethod::real_jordan; });
  }
  return bases;
}

}  // namespace

MetzlerTransform choose_metzler_transform(const Eigen::MatrixXd& A0,
                                          const TransformOptions& options) {
  require_valid(A0);
  Candidates candidates(A0, options);
  return choose(candidates);
}

std::vector<MetzlerTransform> intersection_bases(const Eigen::MatrixXd& A0,
                                                 const TransformOptions& options) {
  require_valid(A0);
  // One candidate set for both: the chosen basis and the further ones are the same candidates.
  Candidates candidates(A0, options);
  std::vector<MetzlerTransform> bases{choose(candidates)};
  std::vector<MetzlerTransform> further = further_bases(candidates, bases.front());
  for (MetzlerTransform& t : further) bases.push_back(std::move(t));
  return bases;
}

}  // namespace lpvbox
