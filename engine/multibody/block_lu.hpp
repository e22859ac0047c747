#pragma once
// LU factorisation of the dependent block Φ_d, one block per set of closure equations that share
// no dependent coordinate. A vehicle's loops fall into such sets (the coach's 21 x 21 Φ_d is
// block diagonal after a permutation), and a partial-pivoting LU of each block gives the same
// factors as one of the whole matrix (pivoting never mixes blocks whose other entries are zero)
// at a fraction of the cost: Eigen factors
// matrices above 16 x 16 blocked, with general-matrix kernels sized for far larger problems
// (a 21 x 21 LU cost 32 k instructions, its 16-column solve 60 k).
//
// The blocks are found from the entries' values (exact zeros) and kept while the entries between
// them stay zero, so every configuration is factored exactly; a matrix found irreducible is kept
// whole while its nonzero entries stay nonzero. The coach's front (both double wishbones and the
// steering linkage) and rear (the axle's links) are blocks of 11 and 10. AD scalars keep one
// block: an entry whose value is zero may carry a nonzero derivative.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <vector>

#include <Eigen/LU>

#include "engine/core/scalar.hpp"

namespace camber {

template <class S>
class BlockLU {
 public:
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

  void compute(const Mat& a) {
    // The blocks of the last factorisation stay valid while every entry between two of them is
    // zero (a finer split would be exact too, a coarser one is needed otherwise).
    // A matrix found irreducible stays so while its nonzero entries stay nonzero.
    const bool sized = a.rows() == n_ && a.cols() == n_ && n_ > 0;
    const bool same = sized && !single_ && stillSplit(a);
    const bool whole = sized && single_ && stillWhole(a);
    n_ = a.rows();
    if (!same) blocks_.clear();
    if (whole || (!same && !split(a))) {
      whole_.compute(a);
      single_ = true;
      if (static_cast<Eigen::Index>(all_.size()) != n_) {
        all_.resize(static_cast<size_t>(n_));
        std::iota(all_.begin(), all_.end(), Eigen::Index(0));
      }
      return;
    }
    single_ = false;
    for (Block& b : blocks_) {
      const Eigen::Index m = static_cast<Eigen::Index>(b.rows.size());
      b.a.resize(m, m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < m; ++j) b.a(i, j) = a(b.rows[static_cast<size_t>(i)], b.cols[static_cast<size_t>(j)]);
      b.norm1 = 0;
      for (Eigen::Index j = 0; j < m; ++j) {
        double s = 0;
        for (Eigen::Index i = 0; i < m; ++i) s += std::abs(value(b.a(i, j)));
        b.norm1 = std::max(b.norm1, s);
      }
      b.lu.compute(b.a);
    }
  }

  Eigen::Index rows() const { return n_; }
  int blocks() const { return single_ ? (n_ > 0 ? 1 : 0) : static_cast<int>(blocks_.size()); }
  // The size of block k (0 <= k < blocks()).
  int blockSize(int k) const { return single_ ? static_cast<int>(n_) : static_cast<int>(blocks_[static_cast<size_t>(k)].rows.size()); }

  // Block k's equations (rows of A) and unknowns (columns of A), for solving block by block.
  const std::vector<Eigen::Index>& blockRows(int k) const { return single_ ? all_ : blocks_[static_cast<size_t>(k)].rows; }
  const std::vector<Eigen::Index>& blockCols(int k) const { return single_ ? all_ : blocks_[static_cast<size_t>(k)].cols; }
  // x_k = A_k⁻¹ r for block k: r's rows are the block's equations in blockRows order, x's rows
  // its unknowns in blockCols order.
  template <class Derived>
  typename Derived::PlainObject solveBlock(int k, const Eigen::MatrixBase<Derived>& r) const {
    const Eigen::PartialPivLU<Mat>& lu = single_ ? whole_ : blocks_[static_cast<size_t>(k)].lu;
    if constexpr (std::is_same_v<S, double>) {
      typename Derived::PlainObject x = r;
      solveInPlace(lu, x.data(), x.rows(), x.cols(), x.rows());
      return x;
    } else {
      return lu.solve(r);
    }
  }

  // x = A⁻¹ b for a vector or a matrix of right-hand sides.
  template <class Derived>
  typename Derived::PlainObject solve(const Eigen::MatrixBase<Derived>& b) const {
    if (single_) return solveBlock(0, b);
    typename Derived::PlainObject x(b.rows(), b.cols());
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const Block& bl = blocks_[k];
      const Eigen::Index m = static_cast<Eigen::Index>(bl.rows.size());
      typename Derived::PlainObject r(m, b.cols());
      for (Eigen::Index i = 0; i < m; ++i) r.row(i) = b.row(bl.rows[static_cast<size_t>(i)]);
      const typename Derived::PlainObject xb = solveBlock(static_cast<int>(k), r);
      for (Eigen::Index i = 0; i < m; ++i) x.row(bl.cols[static_cast<size_t>(i)]) = xb.row(i);
    }
    return x;
  }

  // y = A⁻ᵀ c.
  template <class Derived>
  typename Derived::PlainObject solveTransposed(const Eigen::MatrixBase<Derived>& c) const {
    if (single_) return whole_.transpose().solve(c);
    typename Derived::PlainObject y(c.rows(), c.cols());
    for (const Block& bl : blocks_) {
      const Eigen::Index m = static_cast<Eigen::Index>(bl.rows.size());
      typename Derived::PlainObject r(m, c.cols());
      for (Eigen::Index i = 0; i < m; ++i) r.row(i) = c.row(bl.cols[static_cast<size_t>(i)]);
      const typename Derived::PlainObject yb = bl.lu.transpose().solve(r);
      for (Eigen::Index i = 0; i < m; ++i) y.row(bl.rows[static_cast<size_t>(i)]) = yb.row(i);
    }
    return y;
  }

  // Reciprocal condition estimate in the 1-norm: of the whole matrix (for a block diagonal one,
  // ‖A‖₁ = max ‖A_b‖₁ and ‖A⁻¹‖₁ = max ‖A_b⁻¹‖₁, each block's from its own estimate).
  double rcond() const {
    if (single_) {
      if (n_ == 0) return 1.0;
      const double rc = value(whole_.rcond());
      return std::isnan(rc) ? 0.0 : rc;  // an exactly zero pivot: singular
    }
    double norm = 0, inv = 0;
    for (const Block& b : blocks_) {
      const double rc = value(b.lu.rcond());
      if (!(rc > 0) || !(b.norm1 > 0)) return 0.0;
      norm = std::max(norm, b.norm1);
      inv = std::max(inv, 1.0 / (rc * b.norm1));
    }
    return 1.0 / (norm * inv);
  }

 private:
  struct Block {
    std::vector<Eigen::Index> rows, cols;
    Mat a;
    Eigen::PartialPivLU<Mat> lu;
    double norm1 = 0;
  };

  // x ← A⁻¹ x for the m × cols column-major x (leading dimension ld), A = P⁻¹ L U as `lu` holds
  // it: the permutation, then column-oriented forward and back substitution. For the coach's
  // blocks of 10 and 11 with a few right-hand sides this is a fraction of the instructions of
  // Eigen's general triangular solvers, whose blocking and packing are sized for large systems
  // (9 k instructions per block solve of the dependent rows of R; same arithmetic, other order of
  // the rounding).
  static void solveInPlace(const Eigen::PartialPivLU<Mat>& lu, double* x, Eigen::Index m, Eigen::Index cols, Eigen::Index ld) {
    const Mat& LU = lu.matrixLU();
    const auto& perm = lu.permutationP().indices();
    const double* a = LU.data();
    double tmp[64];
    std::vector<double> big;
    double* y = tmp;
    if (m > 64) {
      big.resize(static_cast<size_t>(m));
      y = big.data();
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      double* xc = x + c * ld;
      for (Eigen::Index i = 0; i < m; ++i) y[perm(i)] = xc[i];  // P b
      for (Eigen::Index j = 0; j < m; ++j) {  // L (unit lower)
        const double yj = y[j];
        if (yj == 0.0) continue;
        const double* col = a + j * m;
        for (Eigen::Index i = j + 1; i < m; ++i) y[i] -= col[i] * yj;
      }
      for (Eigen::Index j = m; j-- > 0;) {  // U
        const double* col = a + j * m;
        const double yj = y[j] /= col[j];
        if (yj == 0.0) continue;
        for (Eigen::Index i = 0; i < j; ++i) y[i] -= col[i] * yj;
      }
      for (Eigen::Index i = 0; i < m; ++i) xc[i] = y[i];
    }
  }

  // The connected components of the rows and columns joined by nonzero entries, each square;
  // false (one block) for AD scalars, a single component, or a component that is not square
  // (a singular matrix: the whole LU then reports it).
  bool split(const Mat& a) {
    if constexpr (!std::is_same_v<S, double>) {
      return false;
    } else {
      const Eigen::Index n = a.rows();
      pattern_.clear();
      if (n < 2 || a.cols() != n) return false;
      pattern_.resize(static_cast<size_t>(n * n));
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i < n; ++i) pattern_[static_cast<size_t>(j * n + i)] = a(i, j) != 0.0;
      parent_.resize(static_cast<size_t>(2 * n));
      std::iota(parent_.begin(), parent_.end(), Eigen::Index(0));
      auto find = [&](Eigen::Index x) {
        while (parent_[static_cast<size_t>(x)] != x) x = parent_[static_cast<size_t>(x)] = parent_[static_cast<size_t>(parent_[static_cast<size_t>(x)])];
        return x;
      };
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i < n; ++i)
          if (a(i, j) != 0.0) parent_[static_cast<size_t>(find(i))] = find(n + j);
      std::vector<Eigen::Index> index(static_cast<size_t>(2 * n), -1);
      for (Eigen::Index k = 0; k < 2 * n; ++k) {
        const Eigen::Index r = find(k);
        if (index[static_cast<size_t>(r)] < 0) {
          index[static_cast<size_t>(r)] = static_cast<Eigen::Index>(blocks_.size());
          blocks_.emplace_back();
        }
        Block& b = blocks_[static_cast<size_t>(index[static_cast<size_t>(r)])];
        (k < n ? b.rows : b.cols).push_back(k < n ? k : k - n);
      }
      const bool ok = blocks_.size() > 1 && std::all_of(blocks_.begin(), blocks_.end(), [](const Block& b) {
                        return !b.rows.empty() && b.rows.size() == b.cols.size();
                      });
      if (!ok) {
        blocks_.clear();
        return false;
      }
      row_block_.assign(static_cast<size_t>(n), 0);
      col_block_.assign(static_cast<size_t>(n), 0);
      for (size_t k = 0; k < blocks_.size(); ++k) {
        for (Eigen::Index r : blocks_[k].rows) row_block_[static_cast<size_t>(r)] = static_cast<Eigen::Index>(k);
        for (Eigen::Index c : blocks_[k].cols) col_block_[static_cast<size_t>(c)] = static_cast<Eigen::Index>(k);
      }
      return true;
    }
  }

  bool stillWhole(const Mat& a) const {
    if constexpr (!std::is_same_v<S, double>) {
      return true;
    } else {
      if (pattern_.size() != static_cast<size_t>(n_ * n_)) return false;
      for (Eigen::Index j = 0; j < n_; ++j)
        for (Eigen::Index i = 0; i < n_; ++i)
          if (pattern_[static_cast<size_t>(j * n_ + i)] && a(i, j) == 0.0) return false;
      return true;
    }
  }

  bool stillSplit(const Mat& a) const {
    if constexpr (!std::is_same_v<S, double>) {
      return false;
    } else {
      for (Eigen::Index j = 0; j < n_; ++j) {
        const Eigen::Index bj = col_block_[static_cast<size_t>(j)];
        for (Eigen::Index i = 0; i < n_; ++i)
          if (row_block_[static_cast<size_t>(i)] != bj && a(i, j) != 0.0) return false;
      }
      return true;
    }
  }

  Eigen::Index n_ = 0;
  bool single_ = true;
  std::vector<Eigen::Index> row_block_, col_block_;  // the block of each row and column
  std::vector<char> pattern_;  // the nonzero entries at the last split (column-major)
  Eigen::PartialPivLU<Mat> whole_;
  std::vector<Block> blocks_;
  std::vector<Eigen::Index> all_;  // 0 … n-1: the rows and columns of the single block
  std::vector<Eigen::Index> parent_;
};

}  // namespace camber
