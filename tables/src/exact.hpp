// Exact integer linear algebra for orientation tests: fraction-free (Bareiss) elimination.
// Two number types: int64_t, with __int128 for the products inside a step (callers check the
// Hadamard bound first, see int64_is_exact), and GMP integers for everything else.
#pragma once

#include <gmpxx.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace isohull::tables::exact {

template <class T>
using Wide = std::conditional_t<std::is_same_v<T, int64_t>, __int128, T>;

template <class T>
int sign_of(const T& x) {
    if constexpr (std::is_same_v<T, int64_t>) return (x > 0) - (x < 0);
    else return sgn(x);
}

// One Bareiss step on row i: a[i][j] = (a[k][k] a[i][j] - a[i][k] a[k][j]) / prev, exactly.
template <class T>
inline T bareiss_update(const T& kk, const T& ij, const T& ik, const T& kj, const T& prev) {
    if constexpr (std::is_same_v<T, int64_t>) {
        const __int128 num = static_cast<__int128>(kk) * ij - static_cast<__int128>(ik) * kj;
        // 128-bit division is a slow library call; most numerators fit in 64 bits.
        const auto low = static_cast<int64_t>(num);
        if (low == num) return low / prev;
        return static_cast<int64_t>(num / prev);
    } else {
        T r = kk * ij - ik * kj;
        mpz_divexact(r.get_mpz_t(), r.get_mpz_t(), prev.get_mpz_t());
        return r;
    }
}

// Determinant of the n x n row-major matrix a (destroyed).
template <class T>
T determinant(T* a, int n) {
    if (n == 0) return T(1);
    int sign = 1;
    T prev(1);
    for (int k = 0; k < n - 1; ++k) {
        if (a[k * n + k] == 0) {
            int p = k + 1;
            while (p < n && a[p * n + k] == 0) ++p;
            if (p == n) return T(0);
            for (int j = k; j < n; ++j) std::swap(a[k * n + j], a[p * n + j]);
            sign = -sign;
        }
        for (int i = k + 1; i < n; ++i) {
            for (int j = k + 1; j < n; ++j)
                a[i * n + j] = bareiss_update(a[k * n + k], a[i * n + j], a[i * n + k], a[k * n + j], prev);
        }
        prev = a[k * n + k];
    }
    T det = a[(n - 1) * n + (n - 1)];
    return sign < 0 ? T(-det) : det;
}

// Cofactors of the last row: out[j] such that det([rows; x]) = sum_j out[j] x_j for the
// (d-1) x d row-major matrix rows. For int64 and small d, Laplace expansion over column
// subsets (every minor of the leading rows, each from the previous level's) beats d Bareiss
// eliminations and needs no division; its values are minors, so the same bound holds.
template <class T>
void last_row_cofactors(const T* rows, int d, T* out) {
    const int m = d - 1;
    if constexpr (std::is_same_v<T, int64_t>) {
        if (d <= 8) {
            int64_t minor[256];
            minor[0] = 1;
            const unsigned full = (1u << d) - 1;
            // Level by level (Gosper's hack walks the masks with r + 1 bits), row r expanded.
            for (int r = 0; r < m; ++r) {
                for (unsigned mask = (2u << r) - 1; mask < full; ) {
                    int64_t sum = 0;
                    int pos = 0;
                    for (unsigned rest = mask; rest; rest &= rest - 1, ++pos) {
                        const int t = std::countr_zero(rest);
                        const int64_t term = rows[r * d + t] * minor[mask ^ (1u << t)];
                        sum += ((r + pos) & 1) ? -term : term;
                    }
                    minor[mask] = sum;
                    const unsigned low = mask & -mask, ripple = mask + low;
                    mask = (((ripple ^ mask) >> 2) / low) | ripple;
                }
            }
            for (int j = 0; j < d; ++j) {
                const int64_t c = minor[full ^ (1u << j)];
                out[j] = ((m + j) & 1) ? -c : c;
            }
            return;
        }
    }
    std::vector<T> a(static_cast<size_t>(m) * m);
    for (int col = 0; col < d; ++col) {
        for (int r = 0; r < m; ++r) {
            int jj = 0;
            for (int j = 0; j < d; ++j)
                if (j != col) a[r * m + jj++] = rows[r * d + j];
        }
        T minor = determinant(a.data(), m);
        out[col] = ((m + col) % 2 == 0) ? minor : T(-minor);
    }
}

// last_row_cofactors for int64 with the size fixed at compile time (K = d <= 4): written out.
template <int K>
inline void last_row_cofactors_fixed(const int64_t* r, int64_t* out) {
    static_assert(K >= 1 && K <= 4);
    if constexpr (K == 1) {
        out[0] = 1;
    } else if constexpr (K == 2) {
        out[0] = -r[1];
        out[1] = r[0];
    } else if constexpr (K == 3) {
        const int64_t *a = r, *b = r + 3;
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    } else {
        const int64_t *a = r, *b = r + 4, *c = r + 8;
        const int64_t s01 = a[0] * b[1] - a[1] * b[0], s02 = a[0] * b[2] - a[2] * b[0], s03 = a[0] * b[3] - a[3] * b[0];
        const int64_t s12 = a[1] * b[2] - a[2] * b[1], s13 = a[1] * b[3] - a[3] * b[1], s23 = a[2] * b[3] - a[3] * b[2];
        // 3 x 3 minors of the three rows without column j, expanded along row c.
        const int64_t m0 = c[1] * s23 - c[2] * s13 + c[3] * s12;
        const int64_t m1 = c[0] * s23 - c[2] * s03 + c[3] * s02;
        const int64_t m2 = c[0] * s13 - c[1] * s03 + c[3] * s01;
        const int64_t m3 = c[0] * s12 - c[1] * s02 + c[2] * s01;
        out[0] = -m0;
        out[1] = m1;
        out[2] = -m2;
        out[3] = m3;
    }
}

// A nonzero integer vector orthogonal to the rows of the (d-1) x d row-major matrix `rows`
// (of rank d - 1), by fraction-free Gauss-Jordan elimination: O(d^3) against the d
// determinants of last_row_cofactors. Every pivot ends up equal to the last one, D, so
// x_free = D and x_pivot(i) = -(row i's entry in the free column). Returns false when the
// rank is below d - 1. `work` holds (d-1) * d entries.
template <class T>
bool kernel_vector(const T* rows, int d, T* out, T* work) {
    const int m = d - 1;
    std::copy(rows, rows + static_cast<size_t>(m) * d, work);
    T prev(1);
    int pivot_col[64];
    int r = 0, free_col = -1;
    for (int c = 0; c < d; ++c) {
        if (r == m) {
            if (free_col < 0) free_col = c;
            continue;
        }
        int p = r;
        while (p < m && work[p * d + c] == 0) ++p;
        if (p == m) {
            if (free_col >= 0) return false;
            free_col = c;
            continue;
        }
        if (p != r)
            for (int j = 0; j < d; ++j) std::swap(work[r * d + j], work[p * d + j]);
        for (int i = 0; i < m; ++i) {
            if (i == r) continue;
            for (int j = 0; j < d; ++j)
                if (j != c) work[i * d + j] = bareiss_update(work[r * d + c], work[i * d + j], work[i * d + c], work[r * d + j], prev);
            work[i * d + c] = 0;
        }
        prev = work[r * d + c];
        pivot_col[r++] = c;
    }
    if (r < m || free_col < 0) return false;
    for (int j = 0; j < d; ++j) out[j] = 0;
    out[free_col] = prev;
    for (int i = 0; i < m; ++i) out[pivot_col[i]] = -work[i * d + free_col];
    return true;
}

// Sign of the determinant of the d x d row-major matrix a (read only).
template <class T>
int orientation_sign(const T* a, int d) {
    if (d == 0) return 1;
    if constexpr (std::is_same_v<T, int64_t>) {
        if (d <= 8) {
            int64_t c[8];
            switch (d) {
                case 2: last_row_cofactors_fixed<2>(a, c); break;
                case 3: last_row_cofactors_fixed<3>(a, c); break;
                case 4: last_row_cofactors_fixed<4>(a, c); break;
                default: last_row_cofactors(a, d, c);
            }
            int64_t s = 0;
            for (int j = 0; j < d; ++j) s += c[j] * a[(d - 1) * d + j];
            return sign_of(s);
        }
    }
    std::vector<T> copy(a, a + static_cast<size_t>(d) * d);
    return sign_of(determinant(copy.data(), d));
}

// Row echelon form of the rows x cols matrix a (destroyed): writes the pivot columns and
// returns their count, the rank. Fraction-free, so intermediate entries are minors of the input.
template <class T>
int pivot_columns(T* a, int rows, int cols, int* pivots) {
    T prev(1);
    int r = 0;
    for (int c = 0; c < cols && r < rows; ++c) {
        int p = r;
        while (p < rows && a[p * cols + c] == 0) ++p;
        if (p == rows) continue;
        if (p != r)
            for (int j = 0; j < cols; ++j) std::swap(a[r * cols + j], a[p * cols + j]);
        for (int i = r + 1; i < rows; ++i) {
            for (int j = c + 1; j < cols; ++j)
                a[i * cols + j] = bareiss_update(a[r * cols + c], a[i * cols + j], a[i * cols + c], a[r * cols + j], prev);
            a[i * cols + c] = 0;
        }
        prev = a[r * cols + c];
        pivots[r++] = c;
    }
    return r;
}

// log2 of the largest value int64 arithmetic meets when the orientation tests of a
// d-dimensional hull run over points whose coordinates are at most max_abs in magnitude:
// every d x d determinant of coordinate differences is bounded by Hadamard's inequality,
// (2 max_abs sqrt(d))^d, and a facet test n . p - c by 2 d max_abs times a (d-1)-minor.
inline double log2_orientation_bound(int dim, int64_t max_abs) {
    double row = std::log2(2.0 * static_cast<double>(max_abs) * std::sqrt(static_cast<double>(dim)) + 1.0);
    double det = row * dim;
    double facet = row * (dim - 1) + std::log2(2.0 * dim * static_cast<double>(max_abs) + 1.0);
    return det > facet ? det : facet;
}

// Bareiss multiplies two minors in __int128 before dividing, so the minors themselves must
// stay below 2^62 to leave room; one bit more is kept for sums.
inline bool int64_is_exact(int dim, int64_t max_abs) { return log2_orientation_bound(dim, max_abs) < 61.0; }

}  // namespace isohull::tables::exact
