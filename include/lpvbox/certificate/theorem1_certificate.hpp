#pragma once
/// @file
/// Certification of input-to-state stability of the polytopic predictor (eq. IP_main) by
/// Theorem 1 of the paper, for the model in the coordinates that `predict` uses.
#include <lpvbox/certificate/sdp_problem.hpp>
#include <lpvbox/certificate/theorem1_lmi.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <optional>
#include <string>

namespace lpvbox {

struct CertifyOptions {
  /// A certificate is reported only when the SDP's optimal margin t* exceeds this. The
  /// variables lie in [-1, 1], so t* is a relative margin; below 1e-6 it is within a few
  /// hundred times the solver's tolerances (1e-8) and says nothing.
  double margin_threshold = 1e-6;
  /// The change of coordinates (the same choice as PredictionOptions::transform).
  TransformOptions transform;
  /// The solver; null means CSDP (CsdpSolver).
  const SdpSolver* solver = nullptr;
};

/// The outcome of certify().
struct CertificationResult {
  /// True only when the SDP's margin exceeds the threshold **and** the independent re-check
  /// passes: then the predictor of eq. (IP_main), in these coordinates, is input-to-state
  /// stable with respect to the input bounds.
  bool feasible = false;
  std::string solver;  ///< name and version
  SdpStatus status = SdpStatus::failed;
  /// The SDP's optimal t* (absent when the solver reached no solution).
  std::optional<double> margin;
  /// The solver's candidate: set whenever it reached a solution, feasible or not.
  std::optional<Theorem1Certificate> certificate;
  /// The re-check of `certificate` (set with it).
  std::optional<CertificateCheck> check;
  /// Why there is no certificate, in plain words (empty when feasible).
  std::string diagnosis;
  /// The coordinates the LMIs were written in.
  MetzlerTransform transform;
  /// \f$\mathcal{A}, R_\pm\f$ of those coordinates, for a user's own checks.
  Theorem1Matrices matrices;
};

/// Solves the LMIs of Theorem 1 for `system`, after the change of coordinates of `predict`
/// (choose_metzler_transform on A0; the dynamics are moved by `similarity` for the `eigen` and
/// `real_jordan` methods and kept as they are otherwise; then \f$A_0' = M - N\f$,
/// \f$\mathcal{A} = [[M, -N], [-N, M]]\f$, \f$R_\pm\f$ from \f$\Delta A_\pm\f$).
/// Normalised as in theorem1_sdp(). When no certificate is found, `diagnosis` says why
/// (certification_diagnosis.hpp).
/// @throws NumericalError when no change of coordinates applies (as predict() does).
CertificationResult certify(const LpvSystem& system, const CertifyOptions& options = {});

}  // namespace lpvbox
