#include <lpvbox/transform/metzler_split.hpp>

#include <cstring>

namespace lpvbox {

MetzlerSplit::MetzlerSplit(const Eigen::MatrixXd& A) { assign(A); }

void MetzlerSplit::assign(const Eigen::MatrixXd& A) {
  // Already the split of A? Each entry of A is M - N exactly (one of them is zero), and the
  // split is a function of A's bits: the same bits mean the same split (the highway's lateral
  // pieces reassign one centre over and over).
  if (metzler_part.rows() == A.rows() && metzler_part.cols() == A.cols() &&
      remainder.rows() == A.rows() && remainder.cols() == A.cols()) {
    bool same = true;
    for (Eigen::Index k = 0; k < A.size() && same; ++k) {
      const double a = metzler_part.data()[k] - remainder.data()[k];
      same = std::memcmp(&a, A.data() + k, sizeof a) == 0;
    }
    if (same) return;
  }
  metzler_part = A;
  remainder.setZero(A.rows(), A.cols());
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      if (i != j && A(i, j) < 0.0) {
        remainder(i, j) = -A(i, j);
        metzler_part(i, j) = 0.0;
      }
}

bool is_metzler(const Eigen::MatrixXd& A) {
  // MetzlerSplit(A).is_exact() without building N: N(i, j) = -A(i, j) > 0 exactly where an
  // off-diagonal entry is negative (NaN and -0 are not), so the two agree on every matrix.
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      if (i != j && A(i, j) < 0.0) return false;
  return true;
}

}  // namespace lpvbox
