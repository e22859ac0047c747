#pragma once
// Kernels of the small dense solves on contiguous rows (many right-hand sides stored row by row:
// forward-AD tangents, one unknown's directions along a row) and columns (one right-hand side,
// column-oriented substitution). Each entry is computed as the plain scalar loop computes it,
// mul then sub with no contraction, so a vectorised kernel and its scalar tail agree bit for bit;
// AVX where the build targets it (CAMBER_X86_64_V3), the scalar loop elsewhere.
#include <algorithm>

#include <Eigen/Core>
#include <Eigen/LU>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace camber::rowops {

// Many right-hand sides stored row by row: row i holds unknown i's values for every right-hand
// side (a forward-AD scalar's directions), the layout every row solve here takes.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// s[c] -= l * y[c], c < n.
inline void subScaled(double* s, const double* y, double l, Eigen::Index n) {
  Eigen::Index c = 0;
#if defined(__AVX__)
  const __m256d lv = _mm256_set1_pd(l);
  for (; c + 4 <= n; c += 4)
    _mm256_storeu_pd(s + c, _mm256_sub_pd(_mm256_loadu_pd(s + c), _mm256_mul_pd(lv, _mm256_loadu_pd(y + c))));
#endif
  for (; c < n; ++c) s[c] -= l * y[c];
}

// yi[c] -= l * yj[c] where yj[c] ≠ 0 (a substitution that skips a zero: a zero's sign is kept).
inline void subScaledNonzero(double* yi, const double* yj, double l, Eigen::Index n) {
  Eigen::Index c = 0;
#if defined(__AVX__)
  const __m256d lv = _mm256_set1_pd(l), zero = _mm256_setzero_pd();
  for (; c + 4 <= n; c += 4) {
    const __m256d a = _mm256_loadu_pd(yi + c), b = _mm256_loadu_pd(yj + c);
    const __m256d keep = _mm256_cmp_pd(b, zero, _CMP_EQ_OQ);
    _mm256_storeu_pd(yi + c, _mm256_blendv_pd(_mm256_sub_pd(a, _mm256_mul_pd(lv, b)), a, keep));
  }
#endif
  for (; c < n; ++c)
    if (yj[c] != 0.0) yi[c] -= l * yj[c];
}

// y[c] /= u, c < n.
inline void divideBy(double* y, double u, Eigen::Index n) {
  Eigen::Index c = 0;
#if defined(__AVX__)
  const __m256d uv = _mm256_set1_pd(u);
  for (; c + 4 <= n; c += 4) _mm256_storeu_pd(y + c, _mm256_div_pd(_mm256_loadu_pd(y + c), uv));
#endif
  for (; c < n; ++c) y[c] /= u;
}

// s[c] = (s[c] - l1 * y1[c]) - l2 * y2[c], c < n: two subScaled in a row, in one pass.
inline void subScaled2(double* s, const double* y1, double l1, const double* y2, double l2, Eigen::Index n) {
  Eigen::Index c = 0;
#if defined(__AVX__)
  const __m256d a = _mm256_set1_pd(l1), b = _mm256_set1_pd(l2);
  for (; c + 4 <= n; c += 4) {
    const __m256d t = _mm256_sub_pd(_mm256_loadu_pd(s + c), _mm256_mul_pd(a, _mm256_loadu_pd(y1 + c)));
    _mm256_storeu_pd(s + c, _mm256_sub_pd(t, _mm256_mul_pd(b, _mm256_loadu_pd(y2 + c))));
  }
#endif
  for (; c < n; ++c) s[c] = (s[c] - l1 * y1[c]) - l2 * y2[c];
}

// y ← U⁻¹ L⁻¹ y for the column-major n × n LU factors a (L unit lower below the diagonal, U on
// and above), one right-hand side: column-oriented forward and back substitution along the
// factors' contiguous columns, a column skipped where its y_j is zero (a zero's sign is kept).
// The columns go in pairs, each entry taking its two updates in one pass in the order of the
// column-by-column loop, so the result is that loop's bit for bit (a test) with half its
// passes over y.
inline void luSubstituteInPlace(const double* a, Eigen::Index n, double* y) {
  auto update2 = [](double* s, const double* c1, double y1, const double* c2, double y2, Eigen::Index m) {
    if (y1 != 0.0 && y2 != 0.0) subScaled2(s, c1, y1, c2, y2, m);
    else if (y1 != 0.0) subScaled(s, c1, y1, m);
    else if (y2 != 0.0) subScaled(s, c2, y2, m);
  };
  Eigen::Index j = 0;
  for (; j + 1 < n; j += 2) {  // L: columns j and j + 1
    const double y0 = y[j];
    if (y0 != 0.0) y[j + 1] -= a[j * n + j + 1] * y0;
    update2(y + j + 2, a + j * n + j + 2, y0, a + (j + 1) * n + j + 2, y[j + 1], n - j - 2);
  }
  Eigen::Index k = n;
  for (; k >= 2; k -= 2) {  // U: columns k - 1 and k - 2
    const Eigen::Index j1 = k - 1, j0 = k - 2;
    const double y1 = y[j1] /= a[j1 * n + j1];
    if (y1 != 0.0) y[j0] -= a[j1 * n + j0] * y1;
    const double y0 = y[j0] /= a[j0 * n + j0];
    update2(y, a + j1 * n, y1, a + j0 * n, y0, j0);
  }
  if (k == 1) y[0] /= a[0];
}

// x ← A⁻¹ x with Eigen's partial-pivoting factors of A (P A = L U): the row exchanges, then
// luSubstituteInPlace. For the integrator's Newton matrices (tens of unknowns, one right-hand
// side per state or sensitivity) a fraction of the instructions of Eigen's blocked triangular
// solves, equal to them to rounding (a test). `work`: n doubles of scratch.
inline void luSolveInPlace(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, double* x, double* work) {
  const Eigen::Index n = lu.rows();
  const auto& perm = lu.permutationP().indices();
  for (Eigen::Index i = 0; i < n; ++i) work[perm(i)] = x[i];  // P x
  luSubstituteInPlace(lu.matrixLU().data(), n, work);
  std::copy_n(work, n, x);
}

// X ← M⁻¹ X for the symmetric positive definite M = L Lᵀ (Eigen's LLT factor L, lower) and the
// n × cols row-major X, substituting along whole rows.
inline void lltSolveRowsInPlace(const Eigen::MatrixXd& L, double* x, Eigen::Index cols) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = x
    for (Eigen::Index k = 0; k < i; ++k) subScaled(x + i * cols, x + k * cols, L(i, k), cols);
    divideBy(x + i * cols, L(i, i), cols);
  }
  for (Eigen::Index i = n; i-- > 0;) {  // Lᵀ x = y
    for (Eigen::Index k = i + 1; k < n; ++k) subScaled(x + i * cols, x + k * cols, L(k, i), cols);
    divideBy(x + i * cols, L(i, i), cols);
  }
}

}  // namespace camber::rowops
