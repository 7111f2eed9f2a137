// The exact self-intersection check (validate/intersections.hpp).
//
// What is decided. Simplices s = conv(S u A) and t = conv(S u B), S their shared vertices (by
// index), A and B the others, intersect illegally when s n t is more than conv(S) (when they
// meet at all, for S empty). Both must be non-degenerate (d affinely independent vertices);
// degenerate simplices are counted on their own and not paired, as then a point has several
// barycentric coordinates and the test below would not be the geometric one.
//
// Candidate pairs. Two simplices that meet have closed bounding boxes that meet. Each simplex
// goes into the bucket of its box's lower corner in a uniform grid whose width on axis a, w_a,
// is a little over the largest box extent on that axis. If boxes of s and t meet, then on every
// axis lo_s <= hi_t and lo_t <= hi_s, so |lo_s - lo_t| <= max(extents) < w_a and their buckets
// differ by at most one on every axis: only the 3^d buckets around a bucket can hold partners
// (w_a is 1.001 times the extent so that the rounding of (lo - origin) / w_a, monotone and
// relatively 1e-16, cannot push two corners two buckets apart). For the extractor's meshes
// every simplex lies in one grid cell (its vertices lie on that cell's edges), so two of them
// can meet only where their cells do: in the same cell or in one of the 3^d - 1 around it that
// share a face (of any dimension) with it, and then within that face. Their boxes are at most
// a cell wide, the buckets a little over a cell, and the candidates are those pairs less the
// ones whose boxes are apart; the boxes make the argument hold for any mesh, rest on the float
// positions as they are (not on the rounding keeping a vertex on its edge), and need no grid.
//
// The pair test, exact:
//  1. Axis planes. Where s's box ends on axis a at the value c where t's box starts (they meet,
//     so hi_s = lo_t), the plane x_a = c supports both: s n t lies in it, and s's points on it
//     are the face of the vertices with x_a == c exactly (a supporting plane meets a simplex in
//     the face of the vertices on it), likewise t's. So s n t equals the intersection of those
//     faces, which still contain S (a shared vertex is in both boxes, so on the plane): drop the
//     vertices off the plane from A and B, and repeat with the faces' boxes. If A or B becomes
//     empty, one face is conv(S), a face of the other, and the pair is legal. This decides
//     almost every pair of neighbouring cells: their simplices meet in the common facet.
//  2. Each simplex's hyperplane. If B's remaining vertices are all strictly on one side of the
//     hyperplane of s, then t's face meets that hyperplane in conv(S) alone, so s n t = conv(S):
//     legal. The same with A and the hyperplane of t. (The first test of Möller's triangle
//     test, in any dimension.)
//  3. Otherwise an exact linear program: in homogeneous coordinates p^ = (p, 1), is there nu
//     (free), alpha >= 0, beta >= 0 with sum nu_s s^ + sum alpha_a a^ - sum beta_b b^ = 0 and
//     sum alpha + sum beta = 1? A
//     point of s n t outside conv(S) gives one (its two barycentric representations, with
//     positive weight on A, subtracted and scaled); conversely a solution splits into two
//     nonnegative combinations of equal weight W > 0 (W = 0 would make alpha and beta zero),
//     one point of both faces, with positive weight on A or on B, so outside conv(S) as the
//     simplices are not degenerate. By Farkas' lemma infeasibility is a hyperplane through S
//     with A strictly on one side and B strictly on the other. The program is solved in double,
//     and its final basis proved in GMP integers (its basic solution is one, or its duals are a
//     certificate of infeasibility); where the proof fails, exact integer-preserving pivots.
// Orientations (signs of determinants of float coordinates) are evaluated in double with a
// forward error bound, and in GMP integers when the bound does not decide.
#include <isohull/validate/intersections.hpp>

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace isohull {

namespace {

constexpr int kMaxPoints = kMaxGridDim + 1;
using PointList = std::array<const float*, kMaxPoints>;

// A few vertex indices, without the heap: a pair is tested in well under a microsecond.
struct Vertices {
    std::array<uint64_t, kMaxGridDim> v{};
    int n = 0;
    void push_back(uint64_t x) { v[n++] = x; }
    bool empty() const { return n == 0; }
    int size() const { return n; }
    const uint64_t* begin() const { return v.data(); }
    const uint64_t* end() const { return v.data() + n; }
};

// A float as an integer times 2^exponent (24 bits of mantissa); 0 for 0.
std::pair<long, int> split_float(float x) {
    int e = 0;
    const float m = std::frexp(x, &e);
    return {static_cast<long>(std::ldexp(m, 24)), e - 24};
}

// sign det [[p_i restricted to axes, 1]] for n + 1 points, n axes, exactly: each column of
// coordinates scaled by a power of two (which keeps the sign) into integers, the first point
// subtracted from the others (the n x n determinant of the differences is the same), then
// fraction-free elimination. Most pairs of a structured mesh have exactly flat quadruples
// (vertices on one grid facet), so this runs often: in place, on scratch kept per thread.
int exact_orientation(const PointList& p, int n, const int* axes) {
    thread_local std::array<mpz_class, kMaxGridDim * kMaxGridDim> a;
    thread_local mpz_class prev, t, first;
    for (int k = 0; k < n; ++k) {
        int low = std::numeric_limits<int>::max();
        for (int i = 0; i <= n; ++i)
            if (p[i][axes[k]] != 0) low = std::min(low, split_float(p[i][axes[k]]).second);
        auto scaled = [&](int i, mpz_class& out) {
            const auto [mantissa, e] = split_float(p[i][axes[k]]);
            out = mantissa;
            if (mantissa != 0) mpz_mul_2exp(out.get_mpz_t(), out.get_mpz_t(), e - low);
        };
        scaled(0, first);
        for (int i = 0; i < n; ++i) {
            scaled(i + 1, a[i * n + k]);
            a[i * n + k] -= first;
        }
    }
    int sign = 1;
    prev = 1;
    for (int k = 0; k < n - 1; ++k) {
        int pivot = k;
        while (pivot < n && sgn(a[pivot * n + k]) == 0) ++pivot;
        if (pivot == n) return 0;
        if (pivot != k) {
            for (int j = k; j < n; ++j) mpz_swap(a[k * n + j].get_mpz_t(), a[pivot * n + j].get_mpz_t());
            sign = -sign;
        }
        for (int i = k + 1; i < n; ++i) {
            for (int j = k + 1; j < n; ++j) {
                mpz_mul(t.get_mpz_t(), a[k * n + k].get_mpz_t(), a[i * n + j].get_mpz_t());
                mpz_submul(t.get_mpz_t(), a[i * n + k].get_mpz_t(), a[k * n + j].get_mpz_t());
                mpz_divexact(a[i * n + j].get_mpz_t(), t.get_mpz_t(), prev.get_mpz_t());
            }
        }
        prev = a[k * n + k];
    }
    return sign * sgn(a[n * n - 1]);
}

// The same sign, from the n x n matrix of differences p_i - p_0 in double. Its determinant is
// expanded along the rows over column subsets (minor[mask]: rows 0..popcount-1, the columns in
// mask), and so is the permanent of the absolute values, P. With u = 2^-53, the differences
// carry a relative error u and the expansion, a sum of k products at level k, adds
// gamma_k = k u / (1 - k u) of the level's permanent: in all under (n^2 + 2n + 2) u P, plus an
// absolute 1e-300 for underflow. Outside that bound the sign is certain.
int orientation(const PointList& p, int n, const int* axes) {
    if (n == 0) return 1;
    double diff[kMaxGridDim][kMaxGridDim];
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) diff[i][k] = double(p[i + 1][axes[k]]) - double(p[0][axes[k]]);
    static constexpr auto popcount = [] {
        std::array<uint8_t, 1 << kMaxGridDim> b{};
        for (unsigned i = 0; i < b.size(); ++i) b[i] = static_cast<uint8_t>(std::popcount(i));
        return b;
    }();
    std::array<double, 1 << kMaxGridDim> det{}, perm{};
    det[0] = perm[0] = 1;
    for (unsigned mask = 1; mask < (1u << n); ++mask) {
        const int row = popcount[mask] - 1;
        double d = 0, q = 0;
        for (unsigned bits = mask; bits; bits &= bits - 1) {
            const int j = std::countr_zero(bits);
            const int position = popcount[mask & ((1u << j) - 1)];
            const double term = diff[row][j] * det[mask & ~(1u << j)];
            d += (row + position) % 2 ? -term : term;
            q += std::abs(diff[row][j]) * perm[mask & ~(1u << j)];
        }
        det[mask] = d;
        perm[mask] = q;
    }
    const unsigned full = (1u << n) - 1;
    const double bound = (n * n + 2 * n + 2) * 1.01 * std::ldexp(1.0, -53) * perm[full] + 1e-300;
    if (det[full] > bound) return 1;
    if (det[full] < -bound) return -1;
    return exact_orientation(p, n, axes);
}

// Exact feasibility of { x >= 0 : M x = b } for integer M and b >= 0 (row-major, rows x cols):
// phase one of the simplex method, an artificial variable per row, Bland's rule (so it
// terminates), in Edmonds' integer-preserving form: the tableau is kept as D times the true
// one, D the last pivot (positive, as the ratio test pivots on positive entries), each update
// (p T_ij - T_ic T_rj) / D_old an exact division. No fractions, no gcds.
bool feasible(const std::vector<mpz_class>& m, const std::vector<mpz_class>& b, int rows, int cols) {
    const int width = cols + rows + 1;  // variables, artificials, right-hand side
    std::vector<mpz_class> t(static_cast<size_t>(rows + 1) * width);
    auto at = [&](int i, int j) -> mpz_class& { return t[static_cast<size_t>(i) * width + j]; };
    std::vector<int> basis(rows);
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) at(i, j) = m[static_cast<size_t>(i) * cols + j];
        at(i, cols + i) = 1;
        at(i, width - 1) = b[i];
        basis[i] = cols + i;
    }
    for (int i = 0; i < rows; ++i)  // cost row: minus the sum of the rows, for the artificials' sum
        for (int j = 0; j < cols; ++j) at(rows, j) -= at(i, j);
    for (int i = 0; i < rows; ++i) at(rows, width - 1) -= at(i, width - 1);
    mpz_class scale = 1, product;
    for (;;) {
        int enter = -1;
        for (int j = 0; j < cols + rows && enter < 0; ++j)
            if (sgn(at(rows, j)) < 0) enter = j;
        if (enter < 0) break;
        int leave = -1;
        for (int i = 0; i < rows; ++i) {
            if (sgn(at(i, enter)) <= 0) continue;
            if (leave < 0) {
                leave = i;
                continue;
            }
            // ratio_i < ratio_leave, both denominators positive
            const int c = cmp(at(i, width - 1) * at(leave, enter), at(leave, width - 1) * at(i, enter));
            if (c < 0 || (c == 0 && basis[i] < basis[leave])) leave = i;
        }
        const mpz_class pivot = at(leave, enter);  // bounded below by 0, so some row qualifies
        for (int i = 0; i <= rows; ++i) {
            if (i == leave) continue;
            const mpz_class f = at(i, enter);
            for (int j = 0; j < width; ++j) {
                product = pivot * at(i, j) - f * at(leave, j);
                mpz_divexact(at(i, j).get_mpz_t(), product.get_mpz_t(), scale.get_mpz_t());
            }
        }
        scale = pivot;
        basis[leave] = enter;
    }
    return sgn(at(rows, width - 1)) == 0;
}

// Row i's bits: the double simplex divides the row by 2^bits (rows of the linear program can be
// 2^150 apart), which is the phase-one cost 2^-bits on its artificial in the unscaled problem.
std::vector<int> row_bits(const std::vector<mpz_class>& m, int rows, int cols) {
    std::vector<int> bits(rows, 0);
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j)
            if (sgn(m[static_cast<size_t>(i) * cols + j]) != 0)
                bits[i] = std::max(bits[i], static_cast<int>(mpz_sizeinbase(m[static_cast<size_t>(i) * cols + j].get_mpz_t(), 2)));
    return bits;
}

// The same phase one in double on the scaled rows, for its final basis only (columns of
// [M I], artificials last): an answer that the exact check below either proves or sends to
// the exact simplex method. Bland's rule with a tolerance; a cap on the pivots in case
// rounding makes it cycle.
std::vector<int> float_basis(const std::vector<mpz_class>& m, const std::vector<mpz_class>& b, int rows, int cols, const std::vector<int>& bits) {
    const int width = cols + rows + 1;
    std::vector<double> t(static_cast<size_t>(rows + 1) * width);
    auto at = [&](int i, int j) -> double& { return t[static_cast<size_t>(i) * width + j]; };
    std::vector<int> basis(rows);
    for (int i = 0; i < rows; ++i) {
        const double scale = std::ldexp(1.0, -bits[i]);
        for (int j = 0; j < cols; ++j) at(i, j) = m[static_cast<size_t>(i) * cols + j].get_d() * scale;
        at(i, cols + i) = 1;
        at(i, width - 1) = b[i].get_d() * scale;
        basis[i] = cols + i;
        for (int j = 0; j < cols; ++j) at(rows, j) -= at(i, j);
        at(rows, width - 1) -= at(i, width - 1);
    }
    constexpr double eps = 1e-12;
    for (int step = 0; step < 64; ++step) {
        int enter = -1;
        for (int j = 0; j < cols + rows && enter < 0; ++j)
            if (at(rows, j) < -eps) enter = j;
        if (enter < 0) break;
        int leave = -1;
        for (int i = 0; i < rows; ++i) {
            if (at(i, enter) <= eps) continue;
            const double ratio = at(i, width - 1) / at(i, enter), best = leave < 0 ? 0 : at(leave, width - 1) / at(leave, enter);
            if (leave < 0 || ratio < best - eps || (ratio <= best + eps && basis[i] < basis[leave])) leave = i;
        }
        if (leave < 0) break;
        const double pivot = at(leave, enter);
        for (int j = 0; j < width; ++j) at(leave, j) /= pivot;
        for (int i = 0; i <= rows; ++i) {
            if (i == leave) continue;
            const double f = at(i, enter);
            if (f != 0)
                for (int j = 0; j < width; ++j) at(i, j) -= f * at(leave, j);
        }
        basis[leave] = enter;
    }
    return basis;
}

// Solves a x = r exactly (a n x n row-major), x = num / den: fraction-free elimination (the
// last pivot den is the determinant up to sign) and back substitution, whose divisions are
// exact as den x is an integer vector (Cramer's rule). False when a is singular. In place on
// scratch kept per thread: GMP numbers that keep their limbs allocate nothing.
bool solve_exact(const std::vector<mpz_class>& a_in, const std::vector<mpz_class>& r_in, int n, std::vector<mpz_class>& num, mpz_class& den) {
    thread_local std::vector<mpz_class> a, r;
    thread_local mpz_class prev, t;
    a.resize(a_in.size()), r.resize(r_in.size());
    for (size_t i = 0; i < a_in.size(); ++i) a[i] = a_in[i];
    for (size_t i = 0; i < r_in.size(); ++i) r[i] = r_in[i];
    prev = 1;
    for (int k = 0; k < n; ++k) {
        int p = k;
        while (p < n && sgn(a[p * n + k]) == 0) ++p;
        if (p == n) return false;
        if (p != k) {
            for (int j = 0; j < n; ++j) mpz_swap(a[k * n + j].get_mpz_t(), a[p * n + j].get_mpz_t());
            mpz_swap(r[k].get_mpz_t(), r[p].get_mpz_t());
        }
        for (int i = k + 1; i < n; ++i) {
            for (int j = k + 1; j < n; ++j) {
                mpz_mul(t.get_mpz_t(), a[k * n + k].get_mpz_t(), a[i * n + j].get_mpz_t());
                mpz_submul(t.get_mpz_t(), a[i * n + k].get_mpz_t(), a[k * n + j].get_mpz_t());
                mpz_divexact(a[i * n + j].get_mpz_t(), t.get_mpz_t(), prev.get_mpz_t());
            }
            mpz_mul(t.get_mpz_t(), a[k * n + k].get_mpz_t(), r[i].get_mpz_t());
            mpz_submul(t.get_mpz_t(), a[i * n + k].get_mpz_t(), r[k].get_mpz_t());
            mpz_divexact(r[i].get_mpz_t(), t.get_mpz_t(), prev.get_mpz_t());
        }
        prev = a[k * n + k];
    }
    den = a[n * n - 1];
    num.resize(n);
    for (int i = n - 1; i >= 0; --i) {
        mpz_mul(t.get_mpz_t(), den.get_mpz_t(), r[i].get_mpz_t());
        for (int j = i + 1; j < n; ++j) mpz_submul(t.get_mpz_t(), a[i * n + j].get_mpz_t(), num[j].get_mpz_t());
        mpz_divexact(num[i].get_mpz_t(), t.get_mpz_t(), a[i * n + i].get_mpz_t());
    }
    return true;
}

// What a basis of phase one proves, exactly: 1 feasible (its basic solution is >= 0 with the
// artificials at 0: a solution), 0 infeasible (its duals y, B^T y = c_B with the scaled
// problem's costs on the artificials, 2^(top - bits_i) times a common 2^-top, satisfy
// y.A_j <= c_j on every column and y.b > 0: by weak duality every solution of phase one costs
// at least y.b > 0, so none has the artificials at 0), -1 neither.
int prove_with_basis(const std::vector<mpz_class>& m, const std::vector<mpz_class>& b, int rows, int cols, const std::vector<int>& bits,
                     const std::vector<int>& basis) {
    const int top = *std::max_element(bits.begin(), bits.end());
    auto cost = [&](int j) {
        mpz_class c = j >= cols;
        if (j >= cols) mpz_mul_2exp(c.get_mpz_t(), c.get_mpz_t(), top - bits[j - cols]);
        return c;
    };
    auto entry = [&](int i, int j) { return j < cols ? m[static_cast<size_t>(i) * cols + j] : mpz_class(j - cols == i); };
    thread_local std::vector<mpz_class> a, at, num, basic_cost;
    thread_local mpz_class den, dot, bound;
    a.resize(static_cast<size_t>(rows) * rows), at.resize(a.size()), basic_cost.resize(rows);
    for (int i = 0; i < rows; ++i)
        for (int k = 0; k < rows; ++k) a[i * rows + k] = entry(i, basis[k]), at[k * rows + i] = a[i * rows + k];
    if (!solve_exact(a, b, rows, num, den)) return -1;
    bool solution = true;
    for (int k = 0; k < rows; ++k)
        if (sgn(num[k]) * sgn(den) < 0 || (basis[k] >= cols && sgn(num[k]) != 0)) solution = false;
    if (solution) return 1;
    for (int k = 0; k < rows; ++k) basic_cost[k] = cost(basis[k]);
    if (!solve_exact(at, basic_cost, rows, num, den)) return -1;
    const int s = sgn(den);  // y = num / den: compare num . A_j with c_j den, flipped for den < 0
    for (int j = 0; j < cols + rows; ++j) {
        if (j < cols) {
            dot = 0;
            for (int i = 0; i < rows; ++i) mpz_addmul(dot.get_mpz_t(), num[i].get_mpz_t(), m[static_cast<size_t>(i) * cols + j].get_mpz_t());
        } else {
            dot = num[j - cols];
        }
        bound = cost(j) * den;
        if (s * cmp(dot, bound) > 0) return -1;
    }
    dot = 0;
    for (int i = 0; i < rows; ++i) mpz_addmul(dot.get_mpz_t(), num[i].get_mpz_t(), b[i].get_mpz_t());
    return s * sgn(dot) > 0 ? 0 : -1;
}

// Feasibility: the double simplex's basis when the exact check proves it, else exact pivots.
bool feasible_fast(const std::vector<mpz_class>& m, const std::vector<mpz_class>& b, int rows, int cols) {
    const std::vector<int> bits = row_bits(m, rows, cols);
    const int proved = prove_with_basis(m, b, rows, cols, bits, float_basis(m, b, rows, cols, bits));
    return proved >= 0 ? proved == 1 : feasible(m, b, rows, cols);
}

class Checker {
public:
    explicit Checker(const Mesh& mesh) : mesh_(mesh), d_(mesh.dim) {
        for (int a = 0; a < d_; ++a) all_axes_[a] = a;
    }

    const float* point(uint64_t v) const { return mesh_.positions.data() + v * d_; }
    const uint64_t* simplex(uint64_t s) const { return mesh_.simplices.data() + s * d_; }

    // Affinely dependent vertices: every projection that drops one axis is flat as well.
    bool degenerate(uint64_t s) const {
        PointList p{};
        for (int i = 0; i < d_; ++i) p[i] = point(simplex(s)[i]);
        for (int drop = 0; drop < d_; ++drop) {
            int axes[kMaxGridDim];
            for (int a = 0, k = 0; a < d_; ++a)
                if (a != drop) axes[k++] = a;
            if (orientation(p, d_ - 1, axes) != 0) return false;
        }
        return true;
    }

    bool intersect(uint64_t s, uint64_t t) const {
        Vertices shared, a, b;
        split(s, t, shared, a, b);
        if (a.empty() || b.empty() || !reduce_by_axis_planes(shared, a, b)) return false;
        if (strictly_one_side(s, b) || strictly_one_side(t, a)) return false;
        ++linear_programs;
        return meet_beyond_shared(shared, a, b);
    }

    mutable int64_t linear_programs = 0;

private:
    void split(uint64_t s, uint64_t t, Vertices& shared, Vertices& a, Vertices& b) const {
        const uint64_t *vs = simplex(s), *vt = simplex(t);
        for (int i = 0; i < d_; ++i) (std::find(vt, vt + d_, vs[i]) != vt + d_ ? shared : a).push_back(vs[i]);
        for (int i = 0; i < d_; ++i)
            if (std::find(vs, vs + d_, vt[i]) == vs + d_) b.push_back(vt[i]);
    }

    // Step 1 of the note: false when the faces are found legal (or apart).
    bool reduce_by_axis_planes(const Vertices& shared, Vertices& a, Vertices& b) const {
        for (bool changed = true; changed;) {
            changed = false;
            for (int axis = 0; axis < d_; ++axis) {
                const auto [lo_a, hi_a] = extent(shared, a, axis);
                const auto [lo_b, hi_b] = extent(shared, b, axis);
                if (hi_a < lo_b || hi_b < lo_a) return false;
                const float c = hi_a == lo_b ? hi_a : hi_b == lo_a ? hi_b : NAN;
                if (std::isnan(c)) continue;
                changed |= keep_on_plane(a, axis, c) | keep_on_plane(b, axis, c);
                if (a.empty() || b.empty()) return false;
            }
        }
        return true;
    }

    std::pair<float, float> extent(const Vertices& shared, const Vertices& own, int axis) const {
        float lo = INFINITY, hi = -INFINITY;
        for (const auto* list : {&shared, &own})
            for (uint64_t v : *list) lo = std::min(lo, point(v)[axis]), hi = std::max(hi, point(v)[axis]);
        return {lo, hi};
    }

    bool keep_on_plane(Vertices& vertices, int axis, float c) const {
        const int before = vertices.n;
        vertices.n = 0;
        for (int i = 0; i < before; ++i)
            if (point(vertices.v[i])[axis] == c) vertices.v[vertices.n++] = vertices.v[i];
        return vertices.n != before;
    }

    // Step 2: the vertices all strictly on one side of simplex s's hyperplane.
    bool strictly_one_side(uint64_t s, const Vertices& vertices) const {
        PointList p{};
        for (int i = 0; i < d_; ++i) p[i] = point(simplex(s)[i]);
        int first = 0;
        for (uint64_t v : vertices) {
            p[d_] = point(v);
            const int side = orientation(p, d_, all_axes_.data());
            if (side == 0 || (first && side != first)) return false;
            first = side;
        }
        return true;
    }

    // Step 3: the linear program over nu+ - nu- (shared), alpha (a), beta (b). Each coordinate
    // row is scaled by a power of two into integers, which changes no solution.
    bool meet_beyond_shared(const Vertices& shared, const Vertices& a, const Vertices& b) const {
        const int rows = d_ + 2, cols = 2 * shared.size() + a.size() + b.size();
        std::vector<uint64_t> column_vertex;
        std::vector<int> column_sign;
        for (uint64_t v : shared) column_vertex.push_back(v), column_vertex.push_back(v), column_sign.push_back(1), column_sign.push_back(-1);
        for (uint64_t v : a) column_vertex.push_back(v), column_sign.push_back(1);
        for (uint64_t v : b) column_vertex.push_back(v), column_sign.push_back(-1);
        std::vector<mpz_class> m(static_cast<size_t>(rows) * cols), rhs(rows);
        for (int k = 0; k < d_; ++k) {
            int low = std::numeric_limits<int>::max();
            for (uint64_t v : column_vertex)
                if (point(v)[k] != 0) low = std::min(low, split_float(point(v)[k]).second);
            for (int j = 0; j < cols; ++j) {
                const auto [mantissa, e] = split_float(point(column_vertex[j])[k]);
                mpz_class& x = m[static_cast<size_t>(k) * cols + j];
                x = column_sign[j] * mantissa;
                if (mantissa != 0) mpz_mul_2exp(x.get_mpz_t(), x.get_mpz_t(), e - low);
            }
        }
        for (int j = 0; j < cols; ++j) {
            m[static_cast<size_t>(d_) * cols + j] = column_sign[j];
            m[static_cast<size_t>(d_ + 1) * cols + j] = j >= 2 * shared.size();  // alpha and beta sum to 1
        }
        rhs[d_ + 1] = 1;
        return feasible_fast(m, rhs, rows, cols);
    }

    const Mesh& mesh_;
    int d_;
    std::array<int, kMaxGridDim> all_axes_{};
};

void check_mesh(const Mesh& mesh) {
    if (mesh.dim < 1 || mesh.dim > kMaxGridDim) throw std::invalid_argument("self-intersections: dimension " + std::to_string(mesh.dim) + " is not 1 to 6");
    for (float x : mesh.positions)
        if (!std::isfinite(x)) throw std::invalid_argument("self-intersections: a vertex position is not finite");
    for (uint64_t v : mesh.simplices)
        if (v >= mesh.num_vertices()) throw std::invalid_argument("self-intersections: a simplex names vertex " + std::to_string(v) + " of " + std::to_string(mesh.num_vertices()));
}

// Bounding boxes and the bucket grid of the design note.
struct Buckets {
    std::vector<float> lo, hi;            // per simplex and axis
    std::vector<uint64_t> order;          // simplices sorted by bucket key
    std::vector<int64_t> key;             // per simplex
    std::unordered_map<int64_t, std::pair<size_t, size_t>> runs;  // key -> [begin, end) in order
    std::array<int64_t, kMaxGridDim> stride{};
};

void make_boxes(const Mesh& mesh, Buckets& g) {
    const int d = mesh.dim;
    const size_t n = mesh.num_simplices();
    g.lo.assign(n * d, INFINITY);
    g.hi.assign(n * d, -INFINITY);
    for (size_t s = 0; s < n; ++s)
        for (int i = 0; i < d; ++i)
            for (int a = 0; a < d; ++a) {
                const float x = mesh.positions[mesh.simplices[s * d + i] * d + a];
                g.lo[s * d + a] = std::min(g.lo[s * d + a], x);
                g.hi[s * d + a] = std::max(g.hi[s * d + a], x);
            }
}

void make_buckets(const Mesh& mesh, Buckets& g) {
    const int d = mesh.dim;
    const size_t n = mesh.num_simplices();
    std::array<double, kMaxGridDim> origin, width, span;
    for (int a = 0; a < d; ++a) {
        double lo = INFINITY, hi = -INFINITY, w = 0;
        for (size_t s = 0; s < n; ++s) lo = std::min(lo, double(g.lo[s * d + a])), hi = std::max(hi, double(g.hi[s * d + a])),
                                       w = std::max(w, double(g.hi[s * d + a]) - g.lo[s * d + a]);
        origin[a] = lo, span[a] = hi - lo, width[a] = w > 0 ? 1.001 * w : 1;
    }
    // Counts per axis with a bucket of margin on each side, so that key +- stride never wraps;
    // wider buckets where their product would not fit.
    for (;;) {
        double total = 1;
        for (int a = 0; a < d; ++a) total *= std::floor(span[a] / width[a]) + 3;
        if (total < 0x1p62) break;  // finite: the caller has simplices, so the spans are
        for (int a = 0; a < d; ++a) width[a] *= 2;
    }
    int64_t stride = 1;
    for (int a = 0; a < d; ++a) g.stride[a] = stride, stride *= static_cast<int64_t>(std::floor(span[a] / width[a])) + 3;
    g.key.resize(n);
    for (size_t s = 0; s < n; ++s) {
        int64_t k = 0;
        for (int a = 0; a < d; ++a) k += (static_cast<int64_t>(std::floor((g.lo[s * d + a] - origin[a]) / width[a])) + 1) * g.stride[a];
        g.key[s] = k;
    }
    g.order.resize(n);
    for (size_t s = 0; s < n; ++s) g.order[s] = s;
    std::stable_sort(g.order.begin(), g.order.end(), [&](uint64_t x, uint64_t y) { return g.key[x] < g.key[y]; });
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && g.key[g.order[j]] == g.key[g.order[i]]) ++j;
        g.runs.emplace(g.key[g.order[i]], std::pair{i, j});
        i = j;
    }
}

bool boxes_meet(const Buckets& g, int d, uint64_t s, uint64_t t) {
    for (int a = 0; a < d; ++a)
        if (g.hi[s * d + a] < g.lo[t * d + a] || g.hi[t * d + a] < g.lo[s * d + a]) return false;
    return true;
}

}  // namespace

bool simplices_intersect(const Mesh& mesh, uint64_t s, uint64_t t) {
    check_mesh(mesh);
    return Checker(mesh).intersect(s, t);
}

IntersectionReport find_self_intersections(const Mesh& mesh, size_t examples) {
    check_mesh(mesh);
    IntersectionReport r;
    const int d = mesh.dim;
    const size_t n = mesh.num_simplices();
    const Checker checker(mesh);
    std::vector<uint8_t> flat(n);
    for (size_t s = 0; s < n; ++s) {
        flat[s] = checker.degenerate(s);
        if (flat[s] && r.degenerate.size() < examples) r.degenerate.push_back(s);
        r.degenerate_simplices += flat[s];
    }
    if (n == 0) return r;  // and no box to bucket
    Buckets g;
    make_boxes(mesh, g);
    make_buckets(mesh, g);
    auto test = [&](uint64_t s, uint64_t t) {
        if (!boxes_meet(g, d, s, t)) return;
        ++r.candidate_pairs;
        if (flat[s] || flat[t] || !checker.intersect(s, t)) return;
        ++r.intersecting_pairs;
        if (r.pairs.size() < examples) r.pairs.emplace_back(std::min(s, t), std::max(s, t));
    };
    int offsets = 1;
    for (int a = 0; a < d; ++a) offsets *= 3;
    // Each unordered pair of buckets once, from the one with the smaller key; buckets in key
    // order, so that the pairs listed do not depend on the hash map.
    for (size_t begin = 0; begin < n;) {
        const int64_t key = g.key[g.order[begin]];
        const auto run = g.runs.at(key);
        begin = run.second;
        for (int o = 0; o < offsets; ++o) {
            int64_t other = key;
            for (int a = 0, rest = o; a < d; ++a, rest /= 3) other += (rest % 3 - 1) * g.stride[a];
            if (other < key) continue;
            const auto it = g.runs.find(other);
            if (it == g.runs.end()) continue;
            for (size_t i = run.first; i < run.second; ++i)
                for (size_t j = other == key ? i + 1 : it->second.first; j < it->second.second; ++j) test(g.order[i], g.order[j]);
        }
    }
    r.linear_programs = checker.linear_programs;
    return r;
}

}  // namespace isohull
