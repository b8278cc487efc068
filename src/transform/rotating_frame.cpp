#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/rotating_frame.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lpvbox {
namespace {

constexpr double u = rounding::unit;
// glibc's cos and sin are within 1 ulp; |cos|, |sin| <= 1, so 2u absolute; doubled for margin.
constexpr double libm_error = 4.0 * u;

/// cos and sin of b t for every t within `delta` of the angle theta_m: the midpoints and radii.
struct Turn {
  double c = 1.0, s = 0.0;                    // cos, sin of the computed angle
  double c_radius = 0.0, s_radius = 0.0;
};

Turn enclose_turn(double theta_m, double delta) {
  Turn out;
  out.c = std::cos(theta_m);
  out.s = std::sin(theta_m);
  // cos(theta + e) - cos(theta) = cos(theta)(cos e - 1) - sin(theta) sin e, |e| <= delta:
  // at most |cos theta| delta^2 / 2 + |sin theta| delta (and the same for sin, crosswise).
  const double ac = std::abs(out.c) + libm_error, as = std::abs(out.s) + libm_error;
  const double half_square = 0.5 * delta * delta;
  const double grow = 1.0 + 16.0 * u;  // the rounding of these few operations
  out.c_radius = std::min((ac * half_square + as * delta + libm_error) * grow, 2.0);
  out.s_radius = std::min((as * half_square + ac * delta + libm_error) * grow, 2.0);
  return out;
}

}  // namespace

RotatingFrame::RotatingFrame(Eigen::Index dimension, std::vector<RotatingBlock> blocks)
    : dimension_(dimension), blocks_(std::move(blocks)) {
  Eigen::Index next = 0;
  for (const RotatingBlock& b : blocks_) {
    LPVBOX_DEMAND(b.first == next && (b.size == 1 || b.size == 2));
    LPVBOX_DEMAND(b.size == 2 ? b.frequency > 0.0 && std::isfinite(b.frequency) : b.frequency == 0.0);
    next += b.size;
  }
  LPVBOX_DEMAND(next == dimension_);
}

double RotatingFrame::abscissa() const {
  double a = -std::numeric_limits<double>::infinity();
  for (const RotatingBlock& b : blocks_) a = std::max(a, b.real_part);
  return a;
}

std::vector<double> RotatingFrame::frequencies() const {
  std::vector<double> out;
  for (const RotatingBlock& b : blocks_) {
    if (b.size == 2) out.push_back(b.frequency);
  }
  return out;
}

Eigen::MatrixXd RotatingFrame::real_parts() const {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(dimension_, dimension_);
  for (const RotatingBlock& b : blocks_) {
    for (Eigen::Index i = 0; i < b.size; ++i) D(b.first + i, b.first + i) = b.real_part;
  }
  return D;
}

Eigen::MatrixXd RotatingFrame::generator() const {
  Eigen::MatrixXd Omega = Eigen::MatrixXd::Zero(dimension_, dimension_);
  for (const RotatingBlock& b : blocks_) {
    if (b.size != 2) continue;
    Omega(b.first, b.first + 1) = b.frequency;
    Omega(b.first + 1, b.first) = -b.frequency;
  }
  return Omega;
}

Eigen::MatrixXd RotatingFrame::block_ones() const {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(dimension_, dimension_);
  for (const RotatingBlock& b : blocks_) P.block(b.first, b.first, b.size, b.size).setOnes();
  return P;
}

void RotatingFrame::rotation(double t, Eigen::Ref<Eigen::MatrixXd> R) const {
  LPVBOX_DEMAND(R.rows() == dimension_ && R.cols() == dimension_);
  R.setZero();
  for (const RotatingBlock& b : blocks_) {
    const Eigen::Index i = b.first;
    if (b.size == 1) {
      R(i, i) = 1.0;
      continue;
    }
    const double angle = b.frequency * t, c = std::cos(angle), s = std::sin(angle);
    R(i, i) = c;
    R(i, i + 1) = s;
    R(i + 1, i) = -s;
    R(i + 1, i + 1) = c;
  }
}

void RotatingFrame::enclose(double t0, double t1, Eigen::Ref<Eigen::MatrixXd> mid,
                            Eigen::Ref<Eigen::MatrixXd> radius) const {
  LPVBOX_DEMAND(t0 <= t1 && mid.rows() == dimension_ && mid.cols() == dimension_ &&
                radius.rows() == dimension_ && radius.cols() == dimension_);
  const double tm = 0.5 * (t0 + t1);
  // [t0, t1] within tm +- half_width (the subtractions are rounded: one ulp up covers them).
  const double half_width = rounding::up(std::max(t1 - tm, tm - t0));
  // Plain stores: Eigen's setZero of a strided Ref spends more on alignment than on 2 n^2 zeros
  // (every rotating step encloses R twice).
  if (mid.outerStride() == dimension_ && radius.outerStride() == dimension_) {
    std::fill_n(mid.data(), dimension_ * dimension_, 0.0);
    std::fill_n(radius.data(), dimension_ * dimension_, 0.0);
  } else {
    for (Eigen::Index j = 0; j < dimension_; ++j) {
      std::fill_n(mid.data() + j * mid.outerStride(), dimension_, 0.0);
      std::fill_n(radius.data() + j * radius.outerStride(), dimension_, 0.0);
    }
  }
  for (const RotatingBlock& b : blocks_) {
    const Eigen::Index i = b.first;
    if (b.size == 1) {
      mid(i, i) = 1.0;
      continue;
    }
    const double theta_m = b.frequency * tm;
    // |b t - theta_m| <= b |t - tm| + |b tm - fl(b tm)|.
    const double delta = (b.frequency * half_width + 2.0 * u * std::abs(theta_m)) * (1.0 + 8.0 * u);
    const Turn turn = enclose_turn(theta_m, delta);
    mid(i, i) = mid(i + 1, i + 1) = turn.c;
    mid(i, i + 1) = turn.s;
    mid(i + 1, i) = -turn.s;
    radius(i, i) = radius(i + 1, i + 1) = turn.c_radius;
    radius(i, i + 1) = radius(i + 1, i) = turn.s_radius;
  }
}

double RotatingFrame::rounding_radius(double t) const {
  // enclose_turn's radii at the rounding-sized delta, with |cos|, |sin| <= 1 (no libm call).
  double delta = 0.0;
  for (const RotatingBlock& b : blocks_) {
    if (b.size == 2) delta = std::max(delta, 2.0 * u * std::abs(b.frequency * t) * (1.0 + 8.0 * u));
  }
  const double a = 1.0 + libm_error;
  return std::min((a * 0.5 * delta * delta + a * delta + libm_error) * (1.0 + 16.0 * u), 2.0);
}

}  // namespace lpvbox
