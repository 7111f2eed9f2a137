// The slicing of a run of mesh simplices (slice.hpp's rules), shared by slice_mesh and
// slice_time. Internal to isohull::slice.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>

#include "cut_cases.hpp"
#include "edge_map.hpp"
#include "layer_index.hpp"

namespace isohull::slice_detail {

// n / d and n % d by a multiplication for n below 2^32 (Lemire's: M = 2^64 / d + 1), by the
// division otherwise: decoding grid edges is most of a new slice vertex's cost.
struct Divisor {
    uint64_t d = 1, m = 0;
    Divisor() = default;
    explicit Divisor(uint64_t divisor) : d(divisor), m(UINT64_MAX / divisor + 1) {}
    uint64_t quotient(uint64_t n) const {
        if (d == 1) return n;  // M would be 2^64
        return n >> 32 ? n / d : static_cast<uint64_t>((static_cast<unsigned __int128>(m) * n) >> 64);
    }
};

// A vertex's side as bits: strictly above (kAbove), on the plane (kOn), and counted as above
// (kCounted: above, or on the plane where those count as above), the bit a case's mask takes.
inline constexpr uint8_t kAbove = 1, kOn = 2, kCounted = 4;
inline uint8_t side_class(double side, bool on_above) {
    return static_cast<uint8_t>((side > 0 ? kAbove | kCounted : 0) | (side == 0 ? kOn | (on_above ? kCounted : 0) : 0));
}

// An indexed run's arrays, for its common case (Slicer::indexed_pieces).
struct IndexedCut {
    const uint32_t* vertices = nullptr;
    const uint32_t* edges = nullptr;
    uint32_t* crossing_of_edge = nullptr;
    uint32_t* crossed = nullptr;
    uint32_t spare = 0;  // the edge slot of crossings counted out
    uint64_t count = 0;  // crossings so far
};

struct Weld {
    uint64_t at, a, b;  // crossings a and b meet at mesh vertex `at` on the plane, in one simplex
};

// What a slice keeps between calls (SliceWorkspace): capacity, never contents.
struct Scratch {
    EdgeMap crossings;
    std::vector<Weld> welds;
    OutputVector<uint64_t> at;        // per crossing: its end on the plane, or UINT64_MAX
    OutputVector<EdgeKey> keys;       // per crossing: its mesh edge (both longer during a run)
    std::vector<uint64_t> on_pieces;  // pieces with every vertex on the plane
    std::vector<double> sides;        // over a dense range of vertices: each one's side
    std::vector<uint8_t> classes;     // over it too: side_class
    std::vector<GridEdge> edges;      // over it too, with a grid: each one's grid edge
    Mesh kept;                        // the welded slice, before it is swapped into the output
};

class Slicer {
public:
    // Writes into `out` (cleared here, its capacity kept). With an index, a run of its
    // simplices reads it instead of sorting and welding by map (the same bytes).
    Slicer(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid, Scratch& scratch, Mesh& out, LayerIndex* index = nullptr);

    // Slices the simplices [begin, end), once after construction or reset; vertices on the
    // plane count as above when on_above.
    void run(uint64_t begin, uint64_t end, bool on_above);
    // Whether some vertex of the simplices run so far lies above the plane; on it.
    bool saw_above() const { return saw_above_; }
    bool saw_on() const { return saw_on_; }
    // Forgets the pieces made so far.
    void reset();
    // The slice, in `out`: the crossings at each vertex on the plane welded sheet by sheet,
    // pieces that come twice from a fold along the plane dropped.
    void finish();

private:
    const Mesh& mesh_;
    Hyperplane plane_;
    int d_ = 0, axis_ = -1;
    int want_sign_ = 1;  // the sign a piece's (path, up vertex) simplex must have in its simplex
    std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> frame_{};
    std::optional<GridShape> grid_;
    std::array<Divisor, kMaxGridDim> size_div_{};  // the grid's axis sizes
    Divisor dim_div_;
    uint64_t edge_limit_ = 0;  // edge codes below it name grid edges
    bool small_grid_ = true;
    std::vector<CutCase> cases_;  // by mask
    Scratch& s_;
    Mesh& out_;  // one vertex per crossed edge, until finish welds them
    LayerIndex* index_ = nullptr;
    bool indexed_ = false;             // this run reads index_
    const GridEdge* edges_ = nullptr;  // the range's grid edges, decoded; null: decoded when asked
    bool saw_above_ = false, saw_on_ = false;
    bool facet_ = false;  // the plane is a grid layer (on_grid_facet)
    uint64_t first_ = 0;  // the first vertex of s_.sides
    uint64_t count_ = 0;  // crossings so far

    double plane_side(uint64_t v) const;  // normal . x - offset
    bool on_grid_facet(uint64_t begin, uint64_t end) const;
    double side(uint64_t v) const { return s_.sides.empty() ? plane_side(v) : s_.sides[v - first_]; }
    template <int D>
    void run(uint64_t begin, uint64_t end, bool on_above);
    template <int D, bool Indexed>
    void cut(uint64_t begin, uint64_t end, bool on_above);
    template <int D, bool Indexed>
    uint64_t* cut_simplex(const CutCase& c, const uint32_t* edges, const uint64_t* id, const uint8_t* cls, bool any_on, int swaps, uint64_t* out);
    template <int D>
    uint64_t* indexed_pieces(const CutCase& c, IndexedCut& x, const uint32_t* edges, const uint64_t* id, int swaps, uint64_t* out) const;
    void weld_at_plane(const CutCase& c, const uint64_t* id, const bool* on, const uint64_t* cross);
    // The crossing of edge (b, a); at: its end on the plane, or UINT64_MAX.
    uint64_t vertex(uint64_t b, uint64_t a, uint64_t at);
    // The same on an indexed run, by the index's slot for its edge (or vertex on the plane);
    // make_vertices finds the rest (index_key).
    uint64_t vertex(uint32_t& slot);
    void index_key(uint64_t k);
    template <int D>
    void make_vertices(uint64_t made);
    template <int D>
    void decode_edge(uint64_t v, GridEdge& g) const;
    template <int D>
    void decode_edges(uint64_t first, uint64_t last, std::vector<GridEdge>& edges) const;
    uint64_t face_code(uint64_t lo, uint64_t hi) const;
    template <int D>
    uint64_t face_code(uint64_t lo, uint64_t hi) const;
    template <int D>
    uint64_t face_code(const GridEdge& eu, const GridEdge& ew) const;
    std::vector<uint64_t> welded(const std::vector<uint64_t>& loose) const;
    std::vector<bool> collapsed(const std::vector<uint64_t>& root) const;
    void folds(const std::vector<uint64_t>& root, std::vector<bool>& dropped) const;
    std::vector<uint64_t> pinches(const std::vector<uint64_t>& root, const std::vector<bool>& dropped) const;
    void renumber(const std::vector<uint64_t>& root, const std::vector<bool>& dropped, const std::vector<uint64_t>& loose, Mesh& kept) const;
};

}  // namespace isohull::slice_detail
