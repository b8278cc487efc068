#include <lpvbox/transform/metzler_split.hpp>

namespace lpvbox {

MetzlerSplit::MetzlerSplit(const Eigen::MatrixXd& A) { assign(A); }

void MetzlerSplit::assign(const Eigen::MatrixXd& A) {
  metzler_part = A;
  remainder.setZero(A.rows(), A.cols());
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      if (i != j && A(i, j) < 0.0) {
        remainder(i, j) = -A(i, j);
        metzler_part(i, j) = 0.0;
      }
}

bool is_metzler(const Eigen::MatrixXd& A) { return MetzlerSplit(A).is_exact(); }

}  // namespace lpvbox
