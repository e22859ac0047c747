#pragma once
// LU factorisation of the dependent block Φ_d, one block per set of closure equations that share
// no dependent coordinate. A vehicle's loops fall into such sets (the coach's 21 x 21 Φ_d is
// block diagonal after a permutation), and a partial-pivoting LU of each block gives the same
// factors as one of the whole matrix (pivoting never mixes blocks whose other entries are zero)
// at a fraction of the cost.
//
// The blocks are found from the entries' values (exact zeros) and kept while the entries between
// them stay zero, so every configuration is factored exactly; a matrix found irreducible is kept
// whole while its nonzero entries stay nonzero. The coach's front (both double wishbones and the
// steering linkage) and rear (the axle's links) are blocks of 11 and 10. AD scalars keep one
// block: an entry whose value is zero may carry a nonzero derivative.
//
// In double each block is factored by our own partial-pivoting LU (the right-looking algorithm
// of Eigen's unblocked LU, with its choice of pivots, without the dynamic-size expression
// overhead that made Eigen's 10 x 10 factorisation 6.5 k instructions; tests/test_formulation.cpp
// compares the solves and the condition estimate with Eigen's). AD scalars use Eigen's
// PartialPivLU of the whole matrix.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/LU>

#include "engine/core/row_kernels.hpp"
#include "engine/core/scalar.hpp"

namespace camber {

template <class S>
class BlockLU {
 public:
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  static constexpr bool kDouble = std::is_same_v<S, double>;

  void compute(const Mat& m) {
    if (m.rows() != m.cols()) throw std::invalid_argument("BlockLU: the matrix is not square");
    if constexpr (kDouble) {
      computeFrom(m.rows(), [&m](Eigen::Index i, Eigen::Index j) -> const double& { return m(i, j); });
    } else {
      resize(m.rows());
      whole_.compute(m);
    }
  }

  // (double) The n × n matrix of entries a(i, j) (a callable returning const double&): the
  // dependent block of Φ_z straight from Φ_z, without a copy.
  template <class Get>
  void computeFrom(Eigen::Index n, const Get& a) {
    static_assert(kDouble, "AD scalars keep one block: BlockLU::compute");
    // The blocks of the last factorisation stay valid while every entry between two of them is
    // zero (a finer split would be exact too, a coarser one is needed otherwise).
    // A matrix found irreducible stays so while its nonzero entries stay nonzero.
    const bool sized = n == n_ && n_ > 0;
    const bool same = sized && !single_ && stillSplit(a);
    const bool whole = sized && single_ && stillWhole(a);
    resize(n);
    if (!same && !whole) blocks_.clear();  // (whole: blocks_ holds the single block)
    if (whole || (!same && !split(a))) {
      // One block of every row and column, factored as the blocks are.
      single_ = true;
      if (blocks_.size() != 1) {
        blocks_.assign(1, Block{});
        blocks_[0].rows = all_;
        blocks_[0].cols = all_;
      }
      factorBlock(blocks_[0], a);
      return;
    }
    single_ = false;
    for (Block& b : blocks_) factorBlock(b, a);
  }

  Eigen::Index rows() const { return n_; }
  int blocks() const { return single_ ? (n_ > 0 ? 1 : 0) : static_cast<int>(blocks_.size()); }
  // The size of block k (0 <= k < blocks()).
  int blockSize(int k) const { return single_ ? static_cast<int>(n_) : static_cast<int>(blocks_[static_cast<size_t>(k)].rows.size()); }

  // Block k's equations (rows of A) and unknowns (columns of A), for solving block by block.
  const std::vector<Eigen::Index>& blockRows(int k) const { return single_ ? all_ : blocks_[static_cast<size_t>(k)].rows; }
  const std::vector<Eigen::Index>& blockCols(int k) const { return single_ ? all_ : blocks_[static_cast<size_t>(k)].cols; }
  // x_k = A_k⁻¹ r for block k: r's rows are the block's equations in blockRows order, x's rows
  // its unknowns in blockCols order. x: a vector, or (double) a row-major matrix of right-hand
  // sides (rowops::RowMatrix), solved in place without allocation.
  template <class Derived>
  void solveBlockInPlace(int k, Eigen::PlainObjectBase<Derived>& x) const {
    if constexpr (kDouble) {
      const Block& b = blocks_[static_cast<size_t>(k)];
      if (x.cols() == 1) {
        solveVector(b, x.data(), x.rows());
      } else {
        static_assert(Derived::IsRowMajor || Derived::ColsAtCompileTime == 1,
                      "BlockLU::solveBlockInPlace: several right-hand sides are stored row-major");
        solveRowsBlock(b, x.data(), x.rows(), x.cols());
      }
    } else {
      (void)k;
      x = whole_.solve(typename Derived::PlainObject(x));
    }
  }

  // x ← A⁻¹ x for a vector or a matrix of right-hand sides (double: a vector by substitution
  // down the factors' columns, without allocation once the scratch has its size; several
  // right-hand sides by solveRowsInPlace, a column-major matrix through a row-major copy).
  template <class Derived>
  void solveInPlace(Eigen::PlainObjectBase<Derived>& x) const {
    if constexpr (!kDouble) {
      x = whole_.solve(typename Derived::PlainObject(x));
    } else if (x.cols() == 1) {
      solveVectorInPlace(x.data(), false);
    } else if constexpr (Derived::IsRowMajor) {
      solveRowsInPlace(x.data(), x.cols());
    } else {
      rowops::RowMatrix r = x;
      solveRowsInPlace(r.data(), r.cols());
      x = r;
    }
  }

  // x = A⁻¹ b for a vector or a matrix of right-hand sides.
  template <class Derived>
  typename Derived::PlainObject solve(const Eigen::MatrixBase<Derived>& b) const {
    typename Derived::PlainObject x = b;
    solveInPlace(x);
    return x;
  }

  // y = A⁻ᵀ c.
  template <class Derived>
  typename Derived::PlainObject solveTransposed(const Eigen::MatrixBase<Derived>& c) const {
    if constexpr (!kDouble) {
      return whole_.transpose().solve(c);
    } else {
      typename Derived::PlainObject y = c;
      if (y.cols() == 1) {
        solveVectorInPlace(y.data(), true);
      } else {
        rowops::RowMatrix r = y;
        solveRowsInPlace(r.data(), r.cols(), true);
        y = r;
      }
      return y;
    }
  }

  // X ← A⁻¹ X (transposed: A⁻ᵀ X) for the n × cols row-major X: right-hand side c's
  // entries in column c, each unknown's (equation's) values along one contiguous row, the layout
  // of forward AD tangents. The substitutions run along whole rows, vectorised across the
  // right-hand sides; every column gets exactly the vector solve's operations in their order, so
  // the results are the same bit for bit as solving column by column (tests/test_formulation.cpp).
  void solveRowsInPlace(double* x, Eigen::Index cols, bool transposed = false) const {
    static_assert(kDouble, "BlockLU::solveRowsInPlace: double factors only");
    scratch_.resize(static_cast<size_t>(n_ * cols));
    // A⁻¹: block bl's equations are its rows, its unknowns its columns; A⁻ᵀ the other way.
    double* y = scratch_.data();
    for (const Block& bl : blocks_) {
      const std::vector<Eigen::Index>& in = transposed ? bl.cols : bl.rows;
      const Eigen::Index m = static_cast<Eigen::Index>(in.size());
      for (Eigen::Index i = 0; i < m; ++i)
        std::copy_n(x + in[static_cast<size_t>(i)] * cols, cols, y + i * cols);
      if (transposed) solveRowsTransposedBlock(bl, y, m, cols);
      else solveRowsBlock(bl, y, m, cols);
      y += m * cols;
    }
    y = scratch_.data();
    for (const Block& bl : blocks_) {
      const std::vector<Eigen::Index>& out = transposed ? bl.rows : bl.cols;
      const Eigen::Index m = static_cast<Eigen::Index>(out.size());
      for (Eigen::Index i = 0; i < m; ++i)
        std::copy_n(y + i * cols, cols, x + out[static_cast<size_t>(i)] * cols);
      y += m * cols;
    }
  }

  // x ← A⁻¹ x (transposed: A⁻ᵀ x) for one vector: each block's equations gathered, solved,
  // scattered to its unknowns.
  void solveVectorInPlace(double* x, bool transposed) const {
    static_assert(kDouble, "BlockLU::solveVectorInPlace: double factors only");
    scratch_.resize(static_cast<size_t>(n_));
    double* y = scratch_.data();
    for (const Block& bl : blocks_) {
      const std::vector<Eigen::Index>& in = transposed ? bl.cols : bl.rows;
      const Eigen::Index m = static_cast<Eigen::Index>(in.size());
      for (Eigen::Index i = 0; i < m; ++i) y[i] = x[in[static_cast<size_t>(i)]];
      if (transposed) solveVectorTransposed(bl, y, m);
      else solveVector(bl, y, m);
      y += m;
    }
    y = scratch_.data();
    for (const Block& bl : blocks_) {
      const std::vector<Eigen::Index>& out = transposed ? bl.rows : bl.cols;
      const Eigen::Index m = static_cast<Eigen::Index>(out.size());
      for (Eigen::Index i = 0; i < m; ++i) x[out[static_cast<size_t>(i)]] = y[i];
      y += m;
    }
  }

  // Reciprocal condition estimate in the 1-norm: of the whole matrix (for a block diagonal one,
  // ‖A‖₁ = max ‖A_b‖₁ and ‖A⁻¹‖₁ = max ‖A_b⁻¹‖₁, each block's from its own estimate: Eigen's
  // estimator, the one its PartialPivLU::rcond uses, on our factors).
  double rcond() const {
    if (n_ == 0) return 1.0;
    if constexpr (!kDouble) {
      const double rc = value(whole_.rcond());
      return std::isnan(rc) ? 0.0 : rc;  // an exactly zero pivot: singular
    } else {
      if (single_) {
        const double rc = blockRcond(blocks_[0]);
        return std::isnan(rc) ? 0.0 : rc;
      }
      double norm = 0, inv = 0;
      for (const Block& b : blocks_) {
        const double rc = blockRcond(b);
        if (!(rc > 0) || !(b.norm1 > 0)) return 0.0;
        norm = std::max(norm, b.norm1);
        inv = std::max(inv, 1.0 / (rc * b.norm1));
      }
      return 1.0 / (norm * inv);
    }
  }

 private:
  struct Block {
    std::vector<Eigen::Index> rows, cols;
    Mat lu;                              // its factors: unit lower L below the diagonal, U on and above
    std::vector<Eigen::Index> swaps;     // row k exchanged with row swaps[k] at step k (P A = L U)
    double norm1 = 0;                    // ‖A_b‖₁
  };

  // A block's factors as Eigen's condition estimator takes a decomposition: solve and
  // adjoint().solve (double).
  struct Factors {
    using MatrixType = Eigen::MatrixXd;
    using Scalar = double;
    using RealScalar = double;
    const Block* b;
    Eigen::Index rows() const { return static_cast<Eigen::Index>(b->rows.size()); }
    Eigen::Index cols() const { return rows(); }
    Eigen::VectorXd solve(const Eigen::VectorXd& v) const {
      Eigen::VectorXd x = v;
      solveVector(*b, x.data(), x.size());
      return x;
    }
    struct Adjoint {
      const Block* b;
      Eigen::VectorXd solve(const Eigen::VectorXd& v) const {
        Eigen::VectorXd x = v;
        solveVectorTransposed(*b, x.data(), x.size());
        return x;
      }
    };
    Adjoint adjoint() const { return Adjoint{b}; }
  };

  // The block's entries from a, its 1-norm, and its factors (double).
  template <class Get>
  void factorBlock(Block& b, const Get& a) {
    const Eigen::Index m = static_cast<Eigen::Index>(b.rows.size());
    b.lu.resize(m, m);
    b.norm1 = 0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index cj = b.cols[static_cast<size_t>(j)];
      double s = 0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double v = a(b.rows[static_cast<size_t>(i)], cj);
        b.lu(i, j) = v;
        s += std::abs(v);
      }
      b.norm1 = std::max(b.norm1, s);
    }
    b.swaps.resize(static_cast<size_t>(m));
    factorInPlace(b.lu.data(), m, b.swaps.data());
  }

  // n_ and all_ (0 … n-1) for an n × n matrix.
  void resize(Eigen::Index n) {
    n_ = n;
    if (static_cast<Eigen::Index>(all_.size()) != n_) {
      all_.resize(static_cast<size_t>(n_));
      std::iota(all_.begin(), all_.end(), Eigen::Index(0));
    }
  }

  // As Eigen's PartialPivLU::rcond: 1 / (‖A‖₁ · the estimate of ‖A⁻¹‖₁).
  static double blockRcond(const Block& b) {
    return Eigen::internal::rcond_estimate_helper(b.norm1, Factors{&b});
  }

  // Partial-pivoting LU of the m × m column-major a in place, as Eigen's unblocked LU: at step k
  // the first entry of largest magnitude in column k at or below the diagonal is the pivot, its
  // row is exchanged with row k across the whole matrix, the column below is divided by the
  // pivot (not when it is zero: the matrix is singular, rcond reports it) and the trailing block
  // takes the rank-one update.
  static void factorInPlace(double* a, Eigen::Index m, Eigen::Index* swaps) {
    for (Eigen::Index k = 0; k < m; ++k) {
      double* ck = a + k * m;
      Eigen::Index p = k;
      double big = std::abs(ck[k]);
      for (Eigen::Index i = k + 1; i < m; ++i)
        if (std::abs(ck[i]) > big) {
          big = std::abs(ck[i]);
          p = i;
        }
      swaps[k] = p;
      if (p != k)
        for (Eigen::Index j = 0; j < m; ++j) std::swap(a[j * m + k], a[j * m + p]);
      const double piv = ck[k];
      if (piv != 0.0)
        for (Eigen::Index i = k + 1; i < m; ++i) ck[i] /= piv;
      for (Eigen::Index j = k + 1; j < m; ++j) {
        double* cj = a + j * m;
        const double akj = cj[k];
        for (Eigen::Index i = k + 1; i < m; ++i) cj[i] -= ck[i] * akj;
      }
    }
  }

  // solveVector and solveVectorTransposed on the m × cols row-major y: the same operations per
  // column (l y_j is l * y_j in both: the product commutes exactly; the vector solve's skip of a
  // zero y_j is subScaledNonzero's).
  static void solveRowsBlock(const Block& b, double* y, Eigen::Index m, Eigen::Index cols) {
    const double* a = b.lu.data();
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index p = b.swaps[static_cast<size_t>(k)];
      if (p != k) std::swap_ranges(y + k * cols, y + (k + 1) * cols, y + p * cols);
    }
    for (Eigen::Index j = 0; j < m; ++j) {  // L (unit lower)
      const double* col = a + j * m;
      for (Eigen::Index i = j + 1; i < m; ++i) rowops::subScaledNonzero(y + i * cols, y + j * cols, col[i], cols);
    }
    for (Eigen::Index j = m; j-- > 0;) {  // U
      const double* col = a + j * m;
      rowops::divideBy(y + j * cols, col[j], cols);
      for (Eigen::Index i = 0; i < j; ++i) rowops::subScaledNonzero(y + i * cols, y + j * cols, col[i], cols);
    }
  }
  static void solveRowsTransposedBlock(const Block& b, double* y, Eigen::Index m, Eigen::Index cols) {
    const double* a = b.lu.data();
    for (Eigen::Index j = 0; j < m; ++j) {  // Uᵀ w = y
      const double* col = a + j * m;
      for (Eigen::Index i = 0; i < j; ++i) rowops::subScaled(y + j * cols, y + i * cols, col[i], cols);
      rowops::divideBy(y + j * cols, col[j], cols);
    }
    for (Eigen::Index j = m; j-- > 0;) {  // Lᵀ v = w
      const double* col = a + j * m;
      for (Eigen::Index i = j + 1; i < m; ++i) rowops::subScaled(y + j * cols, y + i * cols, col[i], cols);
    }
    for (Eigen::Index k = m; k-- > 0;) {
      const Eigen::Index p = b.swaps[static_cast<size_t>(k)];
      if (p != k) std::swap_ranges(y + k * cols, y + (k + 1) * cols, y + p * cols);
    }
  }

  // y ← A⁻¹ y for one vector of the block's size, P A = L U: the row exchanges, then forward and
  // back substitution down the factors' contiguous columns (rowops::luSubstituteInPlace, as the
  // integrator's Newton solve). For the coach's blocks of 10 and 11 a fraction of the
  // instructions of Eigen's general triangular solvers, sized for large systems.
  static void solveVector(const Block& b, double* y, Eigen::Index m) {
    for (Eigen::Index k = 0; k < m; ++k) std::swap(y[k], y[b.swaps[static_cast<size_t>(k)]]);  // P b
    rowops::luSubstituteInPlace(b.lu.data(), m, y);
  }

  // y ← A⁻ᵀ y: Aᵀ = Uᵀ Lᵀ P, so Uᵀ (lower) forward, Lᵀ (unit upper) back, then Pᵀ (the row
  // exchanges in reverse order); each unknown a dot product with a factor column.
  static void solveVectorTransposed(const Block& b, double* y, Eigen::Index m) {
    const double* a = b.lu.data();
    for (Eigen::Index j = 0; j < m; ++j) {  // Uᵀ w = y: row j of Uᵀ is column j of U
      const double* col = a + j * m;
      double s = y[j];
      for (Eigen::Index i = 0; i < j; ++i) s -= col[i] * y[i];
      y[j] = s / col[j];
    }
    for (Eigen::Index j = m; j-- > 0;) {  // Lᵀ v = w: row j of Lᵀ is column j of L below the diagonal
      const double* col = a + j * m;
      double s = y[j];
      for (Eigen::Index i = j + 1; i < m; ++i) s -= col[i] * y[i];
      y[j] = s;
    }
    for (Eigen::Index k = m; k-- > 0;) std::swap(y[k], y[b.swaps[static_cast<size_t>(k)]]);
  }

  // The connected components of the rows and columns joined by nonzero entries, each square;
  // false (one block) for a single component or a component that is not square (a singular
  // matrix: the whole LU then reports it). (double; so are the pattern checks and factorBlock.)
  template <class Get>
  bool split(const Get& a) {
    const Eigen::Index n = n_;
    pattern_.clear();
    if (n < 2) return false;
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
    off_block_.clear();
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i)
        if (row_block_[static_cast<size_t>(i)] != col_block_[static_cast<size_t>(j)]) off_block_.emplace_back(i, j);
    return true;
  }

  template <class Get>
  bool stillWhole(const Get& a) const {
    if (pattern_.size() != static_cast<size_t>(n_ * n_)) return false;
    for (Eigen::Index j = 0; j < n_; ++j)
      for (Eigen::Index i = 0; i < n_; ++i)
        if (pattern_[static_cast<size_t>(j * n_ + i)] && a(i, j) == 0.0) return false;
    return true;
  }

  template <class Get>
  bool stillSplit(const Get& a) const {
    for (const auto& [i, j] : off_block_)
      if (a(i, j) != 0.0) return false;
    return true;
  }

  Eigen::Index n_ = 0;
  bool single_ = true;
  std::vector<Eigen::Index> row_block_, col_block_;  // the block of each row and column
  std::vector<std::pair<Eigen::Index, Eigen::Index>> off_block_;  // (row, column) outside every block
  std::vector<char> pattern_;  // the nonzero entries at the last split (column-major)
  Eigen::PartialPivLU<Mat> whole_;  // AD scalars: the whole matrix
  std::vector<Block> blocks_;       // double: the blocks (one when the matrix is kept whole)
  std::vector<Eigen::Index> all_;  // 0 … n-1: the rows and columns of the single block
  std::vector<Eigen::Index> parent_;
  mutable std::vector<double> scratch_;  // the gathered right-hand sides of a solve
};

}  // namespace camber
