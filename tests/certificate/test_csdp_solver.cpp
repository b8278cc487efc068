// CsdpSolver on problems with known optima, and its traits: silent, independent of a
// param.csdp in the working directory, and safe from several threads.
#include <lpvbox/certificate/csdp_solver.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

namespace lpvbox {
namespace {

/// maximise y subject to [[1, y], [y, 1]] >= 0 and 2 - y >= 0: optimum y = 1.
SdpProblem unit_disc() {
  SdpProblem p;
  p.variable_count = 1;
  p.objective = Eigen::VectorXd::Ones(1);
  SdpBlock lmi;
  lmi.kind = SdpBlock::Kind::dense;
  lmi.size = 2;
  lmi.constant = Eigen::MatrixXd::Identity(2, 2);
  lmi.coefficients.push_back({0, 0, 1, 1.0});
  p.blocks.push_back(lmi);
  SdpBlock bound;
  bound.kind = SdpBlock::Kind::diagonal;
  bound.size = 1;
  bound.constant = Eigen::MatrixXd::Constant(1, 1, 2.0);
  bound.coefficients.push_back({0, 0, 0, -1.0});
  p.blocks.push_back(bound);
  return p;
}

/// maximise y1 + y2 subject to 1 - y1 >= 0, 3 - y1 - 2 y2 >= 0 (a split duplicate entry),
/// y1 + 5 >= 0, y2 + 5 >= 0: optimum y = (1, 1), value 2.
SdpProblem small_lp() {
  SdpProblem p;
  p.variable_count = 2;
  p.objective = Eigen::VectorXd::Ones(2);
  SdpBlock rows;
  rows.kind = SdpBlock::Kind::diagonal;
  rows.size = 4;
  rows.constant = Eigen::Vector4d(1.0, 3.0, 5.0, 5.0);
  rows.coefficients = {{0, 0, 0, -1.0}, {0, 1, 1, -1.0}, {1, 1, 1, -1.0},
                       {1, 1, 1, -1.0}, {0, 2, 2, 1.0},  {1, 3, 3, 1.0}};
  p.blocks.push_back(rows);
  return p;
}

TEST(CsdpSolver, SolvesASmallSdpAndAnLp) {
  const CsdpSolver solver;
  const SdpResult disc = solver.solve(unit_disc());
  ASSERT_EQ(disc.status, SdpStatus::optimal);
  EXPECT_NEAR(disc.solution(0), 1.0, 1e-6);
  const SdpResult lp = solver.solve(small_lp());
  ASSERT_EQ(lp.status, SdpStatus::optimal);
  EXPECT_NEAR(lp.solution(0), 1.0, 1e-6);
  EXPECT_NEAR(lp.solution(1), 1.0, 1e-6);
  EXPECT_NEAR(lp.objective_value, 2.0, 1e-6);
  EXPECT_EQ(solver.name().rfind("CSDP ", 0), 0u);
}

TEST(CsdpSolver, ReportsInfeasibleLmis) {
  // y >= 1 and -y >= 0 (as 1x1 diagonal rows): no solution.
  SdpProblem p;
  p.variable_count = 1;
  p.objective = Eigen::VectorXd::Ones(1);
  SdpBlock rows;
  rows.kind = SdpBlock::Kind::diagonal;
  rows.size = 2;
  rows.constant = Eigen::Vector2d(-1.0, 0.0);
  rows.coefficients = {{0, 0, 0, 1.0}, {0, 1, 1, -1.0}};
  p.blocks.push_back(rows);
  EXPECT_EQ(CsdpSolver().solve(p).status, SdpStatus::infeasible);
}

TEST(CsdpSolver, PrintsNothingAndIgnoresParamFileInWorkingDirectory) {
  namespace fs = std::filesystem;
  const fs::path directory =
      fs::temp_directory_path() / ("lpvbox-csdp-" + std::to_string(getpid()));
  fs::create_directories(directory);
  // A param.csdp asking for verbose output and one iteration: easy_sdp would obey it.
  std::ofstream(directory / "param.csdp") << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\n"
                                             "pinftol=1.0e8\ndinftol=1.0e8\nmaxiter=1\n"
                                             "minstepfrac=0.90\nmaxstepfrac=0.97\n"
                                             "minstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\n"
                                             "tweakgap=0\naffine=0\nprintlevel=3\n"
                                             "perturbobj=1\nfastmode=0\n";
  const fs::path previous = fs::current_path();
  fs::current_path(directory);
  testing::internal::CaptureStdout();
  const SdpResult result = CsdpSolver().solve(unit_disc());
  const std::string printed = testing::internal::GetCapturedStdout();
  fs::current_path(previous);
  fs::remove_all(directory);
  EXPECT_EQ(printed, "");
  EXPECT_EQ(result.status, SdpStatus::optimal);
  EXPECT_NEAR(result.solution(0), 1.0, 1e-6);
}

TEST(CsdpSolver, MalformedProblemIsAnInternalErrorNotAnExit) {
  SdpProblem p = small_lp();
  p.variable_count = 3;  // variable 2 appears nowhere: CSDP would exit(206)
  p.objective = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(CsdpSolver().solve(p), std::logic_error);
  SdpProblem q = unit_disc();
  q.blocks[0].constant(0, 1) = 0.5;  // non-symmetric C
  EXPECT_THROW(CsdpSolver().solve(q), std::logic_error);
}

TEST(CsdpSolver, ConcurrentSolvesAreSerialised) {
  const CsdpSolver solver;
  std::vector<double> results(8, 0.0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i)
    threads.emplace_back(
        [&, i] { results[i] = solver.solve(i % 2 ? unit_disc() : small_lp()).objective_value; });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < results.size(); ++i) EXPECT_NEAR(results[i], i % 2 ? 1.0 : 2.0, 1e-6);
}

}  // namespace
}  // namespace lpvbox
