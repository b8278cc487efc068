// random_system: deterministic, of the requested kind, and runnable by the novel predictor.

#include <lpvbox/errors.hpp>
#include <lpvbox/transform/metzler_transform.hpp>
#include <lpvbox/validation/random_systems.hpp>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <set>
#include <tuple>

namespace lpvbox::validation {
namespace {

bool is_metzler(const Eigen::MatrixXd& M) {
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      if (i != j && M(i, j) < 0.0) return false;
  return true;
}

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
}

TEST(RandomSystems, SameSeedSameSystem) {
  const RandomSystemSpec spec{SystemFamily::complex_eigenvalues, DynamicsForm::affine, 5, true};
  const LpvSystem a = random_system(spec, 42), b = random_system(spec, 42),
                  c = random_system(spec, 43);
  EXPECT_EQ(a.dynamics().A0(), b.dynamics().A0());
  EXPECT_EQ(a.dynamics().delta_plus(), b.dynamics().delta_plus());
  EXPECT_EQ(a.B(), b.B());
  EXPECT_EQ(a.x0().lower, b.x0().lower);
  EXPECT_EQ(a.center(), b.center());
  EXPECT_EQ(a.input().times(), b.input().times());
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_NE(a.dynamics().A0(), c.dynamics().A0());
}

TEST(RandomSystems, EachSpecGivesTheRequestedKind) {
  for (std::size_t index = 0; index < 72; ++index) {
    const RandomSystemSpec spec = suite_spec(index);
    const LpvSystem system = random_system(spec, 1000 + index);
    SCOPED_TRACE(system.name);
    const Eigen::MatrixXd& A0 = system.dynamics().A0();
    ASSERT_EQ(system.state_dimension(), spec.dimension);
    EXPECT_EQ(system.dynamics().form(), spec.form);
    EXPECT_EQ(system.input().times().size() > 1, spec.time_varying_input);
    const Eigen::VectorXcd lambda = eigenvalues(A0);
    EXPECT_LE(lambda.real().maxCoeff(), -0.5 + 1e-9);  // Hurwitz with margin
    switch (spec.family) {
      case SystemFamily::metzler:
        EXPECT_TRUE(is_metzler(A0));
        break;
      case SystemFamily::real_eigenvalues:
        EXPECT_FALSE(is_metzler(A0));
        EXPECT_LT(lambda.imag().cwiseAbs().maxCoeff(), 1e-8);
        break;
      case SystemFamily::complex_eigenvalues:
        EXPECT_FALSE(is_metzler(A0));
        EXPECT_GT(lambda.imag().cwiseAbs().maxCoeff(), 1e-3);
        break;
      case SystemFamily::oscillatory:
        ADD_FAILURE() << "suite_spec never gives the oscillatory family";
        break;
    }
    // The novel predictor runs: a change of coordinates with a Hurwitz symmetric mode.
    const MetzlerTransform transform = choose_metzler_transform(A0);
    EXPECT_LT(transform.symmetric_mode_abscissa, 0.0);
    EXPECT_TRUE(system.x0().is_valid());
    EXPECT_GE(system.horizon, 1.0);
    EXPECT_LE(system.horizon, 2.0);
  }
}

TEST(RandomSystems, TheSuiteCoversEveryFamilyFormAndInputKind) {
  std::set<std::tuple<int, int, bool>> seen;
  std::set<std::pair<int, Eigen::Index>> dimensions;
  for (std::size_t index = 5; index < 5 + 18; ++index) {
    const RandomSystemSpec spec = suite_spec(index);
    seen.insert(
        {static_cast<int>(spec.family), static_cast<int>(spec.form), spec.time_varying_input});
  }
  EXPECT_EQ(seen.size(), 18U);
  for (std::size_t index = 0; index < 200; ++index) {
    const RandomSystemSpec spec = suite_spec(index);
    dimensions.insert({static_cast<int>(spec.family), spec.dimension});
  }
  EXPECT_EQ(dimensions.size(), 8U + 7U + 7U);  // n = 1..8 Metzler, 2..8 for the others
}

TEST(RandomSystems, TheGenericFamilyIsTheSuiteWithTwoToEightStatesOverThreeSeconds) {
  // By hand: 44 = 3 * 14 + 2 (complex), 14 = 3 * 4 + 2 (the third form), 44 / 9 = 4 (even:
  // constant input bounds), 2 + 44 mod 7 = 4; 63 = 3 * 21 (Metzler), 21 = 3 * 7 (the first form),
  // 63 / 9 = 7 (odd: time-varying), 2 + 63 mod 7 = 2 (suite_spec would give 1 + 63 mod 8 = 8).
  const RandomSystemSpec a = generic_spec(44), b = generic_spec(63);
  EXPECT_EQ(a.family, SystemFamily::complex_eigenvalues);
  EXPECT_EQ(static_cast<int>(a.form), 2);
  EXPECT_FALSE(a.time_varying_input);
  EXPECT_EQ(a.dimension, 4);
  EXPECT_EQ(b.family, SystemFamily::metzler);
  EXPECT_EQ(static_cast<int>(b.form), 0);
  EXPECT_TRUE(b.time_varying_input);
  EXPECT_EQ(b.dimension, 2);
  for (std::size_t index = 0; index < 21; ++index) {
    const RandomSystemSpec spec = generic_spec(index);
    EXPECT_GE(spec.dimension, 2);
    EXPECT_LE(spec.dimension, 8);
  }
  // The system is the draw of first_seed + index, over 3 s.
  const LpvSystem system = generic_system(44, 100);
  LpvSystem drawn = random_system(a, 144);
  EXPECT_EQ(system.horizon, 3.0);
  EXPECT_EQ(system.name, drawn.name);
  EXPECT_EQ(system.state_dimension(), 4);
  drawn.horizon = 3.0;
  EXPECT_EQ(system.x0().lower, drawn.x0().lower);
  EXPECT_EQ(system.x0().upper, drawn.x0().upper);
  EXPECT_EQ(system.dt, drawn.dt);
}

TEST(RandomSystems, RejectsImpossibleDimensions) {
  EXPECT_THROW(random_system({SystemFamily::metzler, DynamicsForm::polytope, 0, false}, 1),
               InputError);
  EXPECT_THROW(random_system({SystemFamily::metzler, DynamicsForm::polytope, 9, false}, 1),
               InputError);
  EXPECT_THROW(
      random_system({SystemFamily::complex_eigenvalues, DynamicsForm::polytope, 1, false}, 1),
      InputError);
}

}  // namespace
}  // namespace lpvbox::validation
