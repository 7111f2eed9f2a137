// The cut cases and their orientation.
//
// Orientation without determinants. Let simplex sigma = (v_0 .. v_(d-1)) have its normal N
// towards lower values: det[v_1 - v_0, .., v_(d-1) - v_0, N] > 0, the extractors' convention in
// every dimension. A piece tau = (w_0 .. w_(d-2)) in the plane, with unit normal m pointing
// above, is oriented like the extraction within the plane's frame F when
// det[F^T (w_k - w_0) .., F^T N] > 0, that is when det[w_k - w_0 .., N, m] has the sign of
// delta = det[F, m]. Writing m = m_P + beta N with m_P in sigma's hyperplane, pointing above,
// det[w_k - w_0 .., N, m] = -det[w_k - w_0 .., m_P, N]: tau is right when the simplex
// (tau, any vertex above) has, inside sigma, the orientation -delta.
//
// That orientation is combinatorial. In barycentric coordinates of sigma, the crossing of below
// vertex b_i and above vertex a_j is (1 - l) b_i + l a_j with l in (0, 1), and no piece
// degenerates for any l, so its sign is the one at l = 1/2. There, with the columns ordered
// (b_1 .. b_p, a_1 .. a_q) and the rows the path's cells then a_q, subtracting each row from
// the next leaves one unit step per path step; sorting the steps (below steps first) costs
// (-1)^(inversions), and the two triangular blocks left have determinants 1 and (-1)^(q-1).
// The column order costs the sign of the permutation that takes sigma's order to it.
#include "cut_cases.hpp"

#include <bit>
#include <cmath>

namespace isohull::slice_detail {

namespace {

// The staircase triangulation of Delta^(p-1) x Delta^(q-1): each lattice path from (0, 0) to
// (p-1, q-1) is one simplex, its cells (i, j) the crossing of below vertex i and above vertex j.
struct Staircase {
    std::array<std::array<uint8_t, 2>, kMaxGridDim - 1> cells{};
    int sign = 1;  // (-1)^(inversions + q - 1): the simplex's orientation
};

// The paths with p - 1 below steps among d - 2, in increasing order of their step masks.
std::vector<Staircase> staircases(int d, int p) {
    const int steps = d - 2, q = d - p;
    std::vector<Staircase> out;
    for (uint32_t mask = 0; mask < (1u << steps); ++mask) {
        if (std::popcount(mask) != p - 1) continue;
        Staircase s;
        int i = 0, j = 0, inversions = 0, above_steps = 0;
        s.cells[0] = {0, 0};
        for (int k = 0; k < steps; ++k) {
            if ((mask >> k) & 1) {
                ++i;
                inversions += above_steps;
            } else {
                ++j;
                ++above_steps;
            }
            s.cells[k + 1] = {static_cast<uint8_t>(i), static_cast<uint8_t>(j)};
        }
        s.sign = (inversions + q - 1) % 2 ? -1 : 1;
        out.push_back(s);
    }
    return out;
}

}  // namespace

int wanted_sign(const Hyperplane& h) {
    // delta = det[F, m]: Gram-Schmidt keeps the sign of det[m, e_j (j != k)] = (-1)^k m_k, and
    // moving m last costs (-1)^(d-1).
    const int d = h.dim;
    int k = 0;
    for (int j = 1; j < d; ++j)
        if (std::abs(h.normal[j]) > std::abs(h.normal[k])) k = j;
    const int delta = ((d - 1 - k) % 2 ? -1 : 1) * (h.normal[k] > 0 ? 1 : -1);
    return -delta;
}

std::vector<CutCase> cut_cases(int d) {
    std::vector<CutCase> cases(size_t(1) << d);
    for (uint32_t mask = 1; mask + 1 < (1u << d); ++mask) {
        CutCase& c = cases[mask];
        int below[kMaxGridDim], above[kMaxGridDim];
        for (int k = 0; k < d; ++k) ((mask >> k) & 1 ? above[c.q++] : below[c.p++]) = k;
        int inversions = 0;  // below positions then above positions, against 0 .. d-1
        for (int i = 0; i < c.p; ++i)
            for (int j = 0; j < c.q; ++j) inversions += below[i] > above[j];
        c.grouping_sign = inversions % 2 ? -1 : 1;
        for (int i = 0; i < c.p; ++i)
            for (int j = 0; j < c.q; ++j) c.cell[i * c.q + j] = {static_cast<uint8_t>(below[i]), static_cast<uint8_t>(above[j])};
        for (const Staircase& path : staircases(d, c.p)) {
            std::array<uint8_t, kMaxGridDim - 1> cells{};
            for (int m = 0; m + 1 < d; ++m) cells[m] = static_cast<uint8_t>(path.cells[m][0] * c.q + path.cells[m][1]);
            c.pieces[c.num_pieces] = cells;
            c.piece_sign[c.num_pieces++] = static_cast<int8_t>(path.sign);
        }
    }
    return cases;
}

}  // namespace isohull::slice_detail
