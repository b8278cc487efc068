#include <lpvbox/certificate/csdp_solver.hpp>
#include <lpvbox/errors.hpp>

// CSDP is C; its headers already wrap themselves in extern "C", the outer block is for older
// copies that do not. They define macros (ijtok, ...) that are only used in this file.
extern "C" {
#include <csdp/declarations.h>
}

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#ifndef LPVBOX_CSDP_VERSION
#define LPVBOX_CSDP_VERSION "unknown"
#endif

namespace lpvbox {
namespace {

/// CSDP keeps state in globals (and BLAS/LAPACK workspaces): one solve at a time per process.
std::mutex& csdp_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// CSDP's documented defaults (what initparams gives without a param.csdp file); set here so
/// that a param.csdp in the user's working directory cannot change the result.
paramstruc default_parameters() {
  paramstruc p{};
  p.axtol = 1e-8;
  p.atytol = 1e-8;
  p.objtol = 1e-8;
  p.pinftol = 1e8;
  p.dinftol = 1e8;
  p.maxiter = 100;
  p.minstepfrac = 0.90;
  p.maxstepfrac = 0.97;
  p.minstepp = 1e-8;
  p.minstepd = 1e-8;
  p.usexzgap = 1;
  p.tweakgap = 0;
  p.affine = 0;
  p.perturbobj = 1;
  p.fastmode = 0;
  return p;
}

int to_int(Eigen::Index value) {
  LPVBOX_DEMAND(value >= 0 && value < (Eigen::Index{1} << 30));
  return static_cast<int>(value);
}

/// Every invariant whose violation would make CSDP call exit().
void validate(const SdpProblem& problem) {
  LPVBOX_DEMAND(problem.variable_count > 0);
  LPVBOX_DEMAND(problem.objective.size() == problem.variable_count);
  LPVBOX_DEMAND(!problem.blocks.empty());
  std::vector<bool> used(static_cast<std::size_t>(problem.variable_count), false);
  for (const SdpBlock& block : problem.blocks) {
    LPVBOX_DEMAND(block.size > 0);
    if (block.kind == SdpBlock::Kind::dense) {
      LPVBOX_DEMAND(block.constant.rows() == block.size && block.constant.cols() == block.size);
      LPVBOX_DEMAND(block.constant == block.constant.transpose());  // CSDP compares exactly
    } else {
      LPVBOX_DEMAND(block.constant.rows() == block.size && block.constant.cols() == 1);
    }
    for (const SdpEntry& e : block.coefficients) {
      LPVBOX_DEMAND(e.variable >= 0 && e.variable < problem.variable_count);
      LPVBOX_DEMAND(e.row >= 0 && e.row <= e.col && e.col < block.size);
      LPVBOX_DEMAND(block.kind == SdpBlock::Kind::dense || e.row == e.col);
      if (e.value != 0.0) used[static_cast<std::size_t>(e.variable)] = true;
    }
  }
  // An empty constraint matrix A_i makes CSDP exit(206).
  LPVBOX_DEMAND(std::all_of(used.begin(), used.end(), [](bool u) { return u; }));
}

/// The problem in CSDP's data structures (1-based everywhere), owning all the memory it
/// hands to CSDP. CSDP reads these arrays but never frees or reallocates them.
class CsdpProblemData {
 public:
  explicit CsdpProblemData(const SdpProblem& problem) : n_(0), k_(to_int(problem.variable_count)) {
    const std::size_t block_count = problem.blocks.size();
    block_records_.resize(block_count + 1);
    block_storage_.resize(block_count + 1);
    for (std::size_t b = 1; b <= block_count; ++b) {
      const SdpBlock& block = problem.blocks[b - 1];
      const int size = to_int(block.size);
      n_ += size;
      blockrec& record = block_records_[b];
      record.blocksize = size;
      std::vector<double>& storage = block_storage_[b];
      if (block.kind == SdpBlock::Kind::dense) {
        record.blockcategory = MATRIX;
        storage.assign(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0.0);
        for (int j = 1; j <= size; ++j)
          for (int i = 1; i <= size; ++i)  // C = -F0
            storage[static_cast<std::size_t>(ijtok(i, j, size))] = -block.constant(i - 1, j - 1);
        record.data.mat = storage.data();
      } else {
        record.blockcategory = DIAG;
        storage.assign(static_cast<std::size_t>(size) + 1, 0.0);
        for (int i = 1; i <= size; ++i)
          storage[static_cast<std::size_t>(i)] = -block.constant(i - 1, 0);
        record.data.vec = storage.data();
      }
    }
    C_.nblocks = static_cast<int>(block_count);
    C_.blocks = block_records_.data();

    a_.assign(static_cast<std::size_t>(k_) + 1, 0.0);
    for (int i = 1; i <= k_; ++i) a_[static_cast<std::size_t>(i)] = -problem.objective(i - 1);

    // Merge duplicates per (variable, block, row, col); drop zeros.
    std::vector<std::vector<std::map<std::pair<int, int>, double>>> per_variable(
        static_cast<std::size_t>(k_) + 1,
        std::vector<std::map<std::pair<int, int>, double>>(block_count + 1));
    for (std::size_t b = 1; b <= block_count; ++b) {
      for (const SdpEntry& e : problem.blocks[b - 1].coefficients) {
        auto& cell = per_variable[static_cast<std::size_t>(e.variable) + 1][b];
        cell[{to_int(e.row) + 1, to_int(e.col) + 1}] += e.value;
      }
    }
    constraints_.resize(static_cast<std::size_t>(k_) + 1);
    for (int i = 1; i <= k_; ++i) {
      constraintmatrix& constraint = constraints_[static_cast<std::size_t>(i)];
      constraint.blocks = nullptr;
      // Built from the last block to the first so that the list is in increasing block order.
      for (std::size_t b = block_count; b >= 1; --b) {
        const auto& cells = per_variable[static_cast<std::size_t>(i)][b];
        std::vector<std::pair<std::pair<int, int>, double>> nonzero;
        for (const auto& cell : cells)
          if (cell.second != 0.0) nonzero.push_back(cell);
        if (nonzero.empty()) continue;
        auto& entry_storage = entry_storage_.emplace_back(nonzero.size() + 1, 0.0);
        auto& row_storage = index_storage_.emplace_back(nonzero.size() + 1, 0);
        auto& col_storage = index_storage_.emplace_back(nonzero.size() + 1, 0);
        for (std::size_t e = 0; e < nonzero.size(); ++e) {
          row_storage[e + 1] = nonzero[e].first.first;
          col_storage[e + 1] = nonzero[e].first.second;
          entry_storage[e + 1] = nonzero[e].second;
        }
        sparseblock& sparse = sparse_blocks_.emplace_back();
        sparse.next = constraint.blocks;
        sparse.nextbyblock = nullptr;
        sparse.entries = entry_storage.data();
        sparse.iindices = row_storage.data();
        sparse.jindices = col_storage.data();
        sparse.numentries = static_cast<int>(nonzero.size());
        sparse.blocknum = static_cast<int>(b);
        sparse.blocksize = block_records_[b].blocksize;
        sparse.constraintnum = i;
        // CSDP's Schur complement costs about k nnz^2 per constraint block stored sparse and
        // 2 bs^3 (two matrix products) per block stored dense. easy_sdp's rule
        // (k^2 nnz^2 > bs^3 k / 8) assumes a tuned BLAS; with the reference BLAS of Debian's
        // libsdp the products are several times slower, so dense storage is chosen only when
        // it is clearly cheaper (measured in bench/bench_certify.cpp: 4-6x faster here).
        const double kk = static_cast<double>(k_);
        const double count = static_cast<double>(sparse.numentries);
        const double bs = static_cast<double>(sparse.blocksize);
        sparse.issparse = (kk * count * count > 8.0 * bs * bs * bs && count > 5) ? 0 : 1;
        if (block_records_[b].blockcategory == DIAG) sparse.issparse = 1;
        constraint.blocks = &sparse;
      }
      LPVBOX_DEMAND(constraint.blocks != nullptr);
    }
    link_by_block();
  }

  int n() const { return n_; }
  int k() const { return k_; }
  blockmatrix C() const { return C_; }
  double* a() { return a_.data(); }
  constraintmatrix* constraints() { return constraints_.data(); }
  sparseblock** byblocks() { return byblocks_.data(); }

 private:
  /// The `nextbyblock` chains and `byblocks` heads that sdp() walks (as easy_sdp builds them).
  void link_by_block() {
    for (int i = 1; i <= k_; ++i) {
      for (sparseblock* p = constraints_[static_cast<std::size_t>(i)].blocks; p; p = p->next) {
        if (p->nextbyblock != nullptr) continue;
        sparseblock* previous = nullptr;
        for (int j = i + 1; j <= k_; ++j) {
          for (sparseblock* q = constraints_[static_cast<std::size_t>(j)].blocks; q; q = q->next) {
            if (q->blocknum != p->blocknum) continue;
            if (previous == nullptr) {
              p->nextbyblock = q;
            } else {
              previous->nextbyblock = q;
            }
            q->nextbyblock = nullptr;
            previous = q;
            break;
          }
        }
      }
    }
    byblocks_.assign(static_cast<std::size_t>(C_.nblocks) + 1, nullptr);
    for (int i = 1; i <= k_; ++i)
      for (sparseblock* p = constraints_[static_cast<std::size_t>(i)].blocks; p; p = p->next)
        if (byblocks_[static_cast<std::size_t>(p->blocknum)] == nullptr)
          byblocks_[static_cast<std::size_t>(p->blocknum)] = p;
  }

  int n_;
  int k_;
  blockmatrix C_{};
  std::vector<blockrec> block_records_;
  std::vector<std::vector<double>> block_storage_;
  std::vector<double> a_;
  std::vector<constraintmatrix> constraints_;
  // Deques: growing them never moves the elements CSDP holds pointers to.
  std::deque<sparseblock> sparse_blocks_;
  std::deque<std::vector<double>> entry_storage_;
  std::deque<std::vector<int>> index_storage_;
  std::vector<sparseblock*> byblocks_;
};

/// The work space of sdp(), allocated as easy_sdp does and freed on every path.
class CsdpWorkspace {
 public:
  CsdpWorkspace(blockmatrix C, int n, int k) {
    alloc_mat(C, &work1);
    alloc_mat(C, &work2);
    alloc_mat(C, &work3);
    alloc_mat_packed(C, &bestx);
    alloc_mat_packed(C, &bestz);
    alloc_mat_packed(C, &cholxinv);
    alloc_mat_packed(C, &cholzinv);
    alloc_mat(C, &Zi);
    alloc_mat(C, &dZ);
    alloc_mat(C, &dX);
    const std::size_t vector_size = static_cast<std::size_t>(std::max(n, k)) + 1;
    for (auto& v : workvec) v.assign(vector_size, 0.0);
    diagO.assign(vector_size, 0.0);
    const std::size_t k1 = static_cast<std::size_t>(k) + 1;
    besty.assign(k1, 0.0);
    rhs.assign(k1, 0.0);
    dy.assign(k1, 0.0);
    dy1.assign(k1, 0.0);
    Fp.assign(k1, 0.0);
    ldam = (k % 2 == 0) ? k + 1 : k;  // easy_sdp's choice, for cache behaviour
    O.assign(static_cast<std::size_t>(ldam) * static_cast<std::size_t>(ldam), 0.0);
  }
  ~CsdpWorkspace() {
    free_mat(work1);
    free_mat(work2);
    free_mat(work3);
    free_mat_packed(bestx);
    free_mat_packed(bestz);
    free_mat_packed(cholxinv);
    free_mat_packed(cholzinv);
    free_mat(Zi);
    free_mat(dZ);
    free_mat(dX);
    for (sparseblock* p = fill.blocks; p != nullptr;) {
      std::free(p->entries);
      std::free(p->iindices);
      std::free(p->jindices);
      sparseblock* next = p->next;
      std::free(p);
      p = next;
    }
  }
  CsdpWorkspace(const CsdpWorkspace&) = delete;
  CsdpWorkspace& operator=(const CsdpWorkspace&) = delete;

  blockmatrix work1{}, work2{}, work3{}, bestx{}, bestz{}, cholxinv{}, cholzinv{}, Zi{}, dZ{}, dX{};
  constraintmatrix fill{nullptr};
  std::vector<double> workvec[8];
  std::vector<double> diagO, besty, rhs, dy, dy1, Fp, O;
  int ldam = 0;
};

/// The starting point of initsoln, freed on every path.
struct CsdpSolution {
  blockmatrix X{}, Z{};
  double* y = nullptr;
  ~CsdpSolution() {
    if (X.blocks) free_mat(X);
    if (Z.blocks) free_mat(Z);
    std::free(y);
  }
};

SdpStatus to_status(int code) {
  switch (code) {
    case 0:
      return SdpStatus::optimal;
    case 1:
      return SdpStatus::unbounded;  // CSDP's primal infeasible: the LMIs' objective unbounded
    case 2:
      return SdpStatus::infeasible;  // CSDP's dual infeasible: the LMIs have no solution
    case 3:
      return SdpStatus::reduced_accuracy;
    default:
      return SdpStatus::failed;
  }
}

}  // namespace

std::string CsdpSolver::name() const { return std::string("CSDP ") + LPVBOX_CSDP_VERSION; }

SdpResult CsdpSolver::solve(const SdpProblem& problem) const {
  validate(problem);
  CsdpProblemData data(problem);
  const std::lock_guard<std::mutex> lock(csdp_mutex());

  CsdpWorkspace ws(data.C(), data.n(), data.k());
  CsdpSolution start;
  initsoln(data.n(), data.k(), data.C(), data.a(), data.constraints(), &start.X, &start.y,
           &start.Z);
  const int printlevel = 0;
  makefill(data.k(), data.C(), data.constraints(), &ws.fill, ws.work1, printlevel);
  sort_entries(data.k(), data.C(), data.constraints());

  double primal_objective = 0.0, dual_objective = 0.0;
  const int code =
      sdp(data.n(), data.k(), data.C(), data.a(), 0.0, data.constraints(), data.byblocks(), ws.fill,
          start.X, start.y, start.Z, ws.cholxinv, ws.cholzinv, &primal_objective, &dual_objective,
          ws.work1, ws.work2, ws.work3, ws.workvec[0].data(), ws.workvec[1].data(),
          ws.workvec[2].data(), ws.workvec[3].data(), ws.workvec[4].data(), ws.workvec[5].data(),
          ws.workvec[6].data(), ws.workvec[7].data(), ws.diagO.data(), ws.bestx, ws.besty.data(),
          ws.bestz, ws.Zi, ws.O.data(), ws.rhs.data(), ws.dZ, ws.dX, ws.dy.data(), ws.dy1.data(),
          ws.Fp.data(), printlevel, default_parameters());

  SdpResult result;
  result.solver_code = code;
  result.status = to_status(code);
  result.solution.resize(problem.variable_count);
  for (Eigen::Index i = 0; i < problem.variable_count; ++i) result.solution(i) = start.y[i + 1];
  result.objective_value = problem.objective.dot(result.solution);
  return result;
}

}  // namespace lpvbox
