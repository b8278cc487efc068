#include <lpvbox/certificate/certification_diagnosis.hpp>
#include <lpvbox/certificate/csdp_solver.hpp>
#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>
#include <lpvbox/transform/metzler_split.hpp>

#include "../numerical_checks.hpp"

#include <cstdio>
#include <limits>
#include <string>

namespace lpvbox {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

std::string no_certificate_text() { return "no certificate can be computed for this model"; }

std::string status_text(const SdpResult& result) {
  switch (result.status) {
    case SdpStatus::infeasible:
      return "reports the LMIs infeasible";
    case SdpStatus::unbounded:
      return "reports the problem unbounded";
    case SdpStatus::failed:
      break;
    case SdpStatus::optimal:
    case SdpStatus::reduced_accuracy:
      return "solved it";
  }
  return "stopped without a solution (return code " + std::to_string(result.solver_code) + ")";
}

}  // namespace

namespace {
CertificationResult certify_checked(const LpvSystem& system, const CertifyOptions& options);
}  // namespace

CertificationResult certify(const LpvSystem& system, const CertifyOptions& options) {
  try {
    return certify_checked(system, options);
  } catch (const detail::ScaleError& e) {
    // An InputError or a NumericalError, as the size of the model's entries says (issue 24).
    detail::rethrow_scale_error(e, system, std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::quiet_NaN());
  }
}

namespace {
CertificationResult certify_checked(const LpvSystem& system, const CertifyOptions& options) {
  static const CsdpSolver default_solver;
  const SdpSolver& solver = options.solver ? *options.solver : default_solver;

  CertificationResult result;
  result.solver = solver.name();
  // The coordinates of predict(): the dynamics move for eigen, real_jordan and rotating.
  result.transform = choose_metzler_transform(system.dynamics().A0(), options.transform);
  UncertainDynamics dynamics = result.transform.apply(system.dynamics());
  if (result.transform.is_time_varying()) {
    // The rotating predictor is dominated by eq. (IP_main) with A0 = D and the constant bounds
    // Delta A_+ = Delta A_- = K >= |G(t, theta)| (docs/soundness.md section 7): a certificate
    // of that predictor is one for the rotating predictor (max aggregations).
    detail::require_finite(dynamics.A0(), "the change of coordinates S^-1 A0 S", no_certificate_text());
    const RotatingPredictor rotating(dynamics, result.transform.S_inverse * system.B(),
                                     system.input(), result.transform.frame);
    const Eigen::MatrixXd K = rotating.vertex_magnitude();
    const Eigen::MatrixXd D = result.transform.frame.real_parts();
    dynamics = UncertainDynamics::interval(D - K, D + K, D);
  }
  // Issue 24: S^-1 A S of a model with extreme entries may overflow.
  const std::string no_certificate = no_certificate_text();
  detail::require_finite(dynamics.A0(), "the change of coordinates S^-1 A0 S", no_certificate);
  detail::require_finite(dynamics.delta_plus(), "the change of coordinates of Delta A_+",
                         no_certificate);
  detail::require_finite(dynamics.delta_minus(), "the change of coordinates of Delta A_-",
                         no_certificate);
  // M and N of the dynamics the predictor actually runs on (PolytopicPredictor's split).
  MetzlerSplit split(dynamics.A0());
  result.transform.metzler_part = std::move(split.metzler_part);
  result.transform.remainder = std::move(split.remainder);
  result.matrices = theorem1_matrices(result.transform.metzler_part, result.transform.remainder,
                                      dynamics.delta_plus(), dynamics.delta_minus());

  // The LMIs' data must be finite (issue 24): sums of large Delta A_i may overflow.
  for (const Eigen::MatrixXd* m :
       {&result.matrices.linear, &result.matrices.R_plus, &result.matrices.R_minus}) {
    detail::require_finite(*m, "the matrices of Theorem 1's LMIs", no_certificate);
  }
  const Theorem1Sdp sdp = theorem1_sdp(result.matrices);
  const SdpResult solved = solver.solve(sdp.problem);
  result.status = solved.status;
  const bool solved_ok =
      solved.status == SdpStatus::optimal || solved.status == SdpStatus::reduced_accuracy;
  if (solved_ok) {
    result.margin = solved.solution(sdp.margin_variable());
    result.certificate = sdp.certificate(solved.solution);
    result.check = check_certificate(result.matrices, *result.certificate);
    result.feasible = *result.margin > options.margin_threshold && result.check->passes();
  }
  if (result.feasible) return result;

  if (const auto obstruction = find_obstruction(system.dynamics(), dynamics, result.transform)) {
    result.diagnosis = *obstruction;
  } else if (!solved_ok) {
    result.diagnosis = "the SDP solver (" + result.solver + ") " + status_text(solved) +
                       "; no certificate could be computed";
  } else if (*result.margin <= options.margin_threshold) {
    result.diagnosis =
        "the SDP of Theorem 1 proves that no certificate exists: its optimal margin t* = " +
        number(*result.margin) + " is not above " + number(options.margin_threshold) +
        " (no diagonal P, Q, ... with Upsilon + tI <= 0 and every strict condition >= t > 0); "
        "the conditions are sufficient only, so the predictor may still be stable";
  } else {
    result.diagnosis = "the solver's candidate (margin " + number(*result.margin) +
                       ") fails the independent re-check: largest eigenvalue of Upsilon " +
                       number(result.check->max_eig_upsilon) + ", smallest strict condition " +
                       number(result.check->min_positivity) +
                       "; it is not reported as a certificate";
  }
  return result;
}
}  // namespace

}  // namespace lpvbox
