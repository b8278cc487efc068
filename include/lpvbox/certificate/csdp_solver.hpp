#pragma once
/// @file
/// CSDP (Borchers, a primal-dual interior-point SDP solver; Debian libsdp-dev) behind SdpSolver.
#include <lpvbox/certificate/sdp_problem.hpp>

namespace lpvbox {

/// Solves an SdpProblem with CSDP's `sdp()` routine.
///
/// What it handles for the caller:
/// - CSDP prints its iterations and reads `param.csdp` from the working directory when called
///   through `easy_sdp`; this calls `sdp()` directly with printlevel 0 and CSDP's documented
///   default parameters, so nothing is printed and no file is read.
/// - CSDP calls `exit()` on malformed input (an empty constraint, a non-symmetric C, a bad
///   index); the problem is validated first (LPVBOX_DEMAND) and converted to 1-based, upper
///   triangular, duplicate-free sparse blocks.
/// - CSDP keeps global state and is not reentrant: every call holds one process-wide mutex.
class CsdpSolver final : public SdpSolver {
 public:
  SdpResult solve(const SdpProblem& problem) const override;
  std::string name() const override;
};

}  // namespace lpvbox
