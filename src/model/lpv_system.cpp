#include <lpvbox/errors.hpp>
#include <lpvbox/model/lpv_system.hpp>

#include <string>

namespace lpvbox {
namespace {

std::string count(Eigen::Index n) { return std::to_string(n); }

}  // namespace

LpvSystem::LpvSystem(UncertainDynamics dynamics, Eigen::MatrixXd B, InputBounds input, Box x0,
                     Eigen::VectorXd center)
    : dynamics_(std::move(dynamics)),
      B_(std::move(B)),
      input_(std::move(input)),
      x0_(std::move(x0)),
      center_(std::move(center)) {
  const Eigen::Index n = dynamics_.dimension();
  if (B_.size() == 0) B_ = Eigen::MatrixXd::Identity(n, n);
  if (center_.size() == 0) center_ = Eigen::VectorXd::Zero(n);
  if (B_.rows() != n) {
    throw InputError("B: expected " + count(n) + " rows (one per state), got " + count(B_.rows()));
  }
  if (!B_.allFinite()) throw InputError("B: expected finite numbers, got NaN or infinity");
  if (input_.dimension() != B_.cols()) {
    throw InputError("input: expected " + count(B_.cols()) + " bounds (one per column of B), got " +
                     count(input_.dimension()));
  }
  if (x0_.lower.size() != n || x0_.upper.size() != n) {
    throw InputError("x0: expected " + count(n) + " lower and upper bounds, got " +
                     count(x0_.lower.size()) + " and " + count(x0_.upper.size()));
  }
  if (!x0_.lower.allFinite() || !x0_.upper.allFinite()) {
    throw InputError("x0: expected finite numbers, got NaN or infinity");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (x0_.lower(i) > x0_.upper(i)) {
      throw InputError("x0.lower[" + count(i) + "]: expected lower <= upper, got " +
                       std::to_string(x0_.lower(i)) + " > " + std::to_string(x0_.upper(i)));
    }
  }
  if (center_.size() != n) {
    throw InputError("center: expected " + count(n) + " numbers, got " + count(center_.size()));
  }
  if (!center_.allFinite()) throw InputError("center: expected finite numbers, got NaN or infinity");
  for (Eigen::Index i = 0; i < n; ++i) state_names.push_back("x" + count(i + 1));
  for (Eigen::Index j = 0; j < B_.cols(); ++j) input_names.push_back("d" + count(j + 1));
}

}  // namespace lpvbox
