// The slicing of a run of mesh simplices (slice.hpp's rules), shared by slice_mesh and
// slice_time. Internal to isohull::slice.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>

namespace isohull::slice_detail {

// A crossed mesh edge (lo < hi): one slice vertex before the vertices on the plane are welded.
struct EdgeKey {
    uint64_t lo = 0, hi = 0;
    bool operator==(const EdgeKey&) const = default;
};

// Welding: each crossed edge's output vertex, open addressing, grown at half load. Its memory
// follows the slice's size, not the mesh's.
class EdgeMap {
public:
    EdgeMap();
    // The id stored for key, or the fresh id `next` stored now (and *inserted set).
    uint64_t find_or_add(EdgeKey key, uint64_t next, bool* inserted);
    void clear();

private:
    struct Slot {
        EdgeKey key{UINT64_MAX, UINT64_MAX};  // empty
        uint64_t id = 0;
    };
    std::vector<Slot> slots_;
    size_t used_ = 0;
    void grow();
};

// The staircase triangulation of Delta^(p-1) x Delta^(q-1): each lattice path from (0, 0) to
// (p-1, q-1) is one simplex, its cells (i, j) the crossing of below vertex i and above vertex j.
struct Staircase {
    std::array<std::array<uint8_t, 2>, kMaxGridDim - 1> cells{};
    int sign = 1;  // (-1)^(inversions + q - 1): the simplex's orientation, see slicer.cpp
};

class Slicer {
public:
    Slicer(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid);

    // Slices the simplices [begin, end); vertices on the plane count as above when on_above.
    void run(uint64_t begin, uint64_t end, bool on_above);
    // Whether some vertex of the simplices run so far lies above the plane; on it.
    bool saw_above() const { return saw_above_; }
    bool saw_on() const { return saw_on_; }
    // Forgets the pieces made so far.
    void reset();
    // The slice: the crossings at each vertex on the plane welded sheet by sheet, pieces that
    // come twice from a fold along the plane dropped, vertices numbered by first use.
    Mesh finish();

private:
    const Mesh& mesh_;
    Hyperplane plane_;
    int d_ = 0, axis_ = -1;
    int want_sign_ = 1;  // the sign a piece's (path, up vertex) simplex must have in its simplex
    std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> frame_{};
    std::optional<GridShape> grid_;
    std::array<std::vector<Staircase>, kMaxGridDim> paths_;  // by p, the number of below vertices
    EdgeMap crossings_;
    Mesh out_;  // one vertex per crossed edge
    struct Weld {
        uint64_t at, a, b;  // crossings a and b meet at mesh vertex `at` on the plane, in one simplex
    };
    std::vector<Weld> welds_;
    std::vector<uint64_t> at_;         // per crossing: its end on the plane, or UINT64_MAX
    std::vector<EdgeKey> keys_;        // per crossing: its mesh edge
    std::vector<uint64_t> on_pieces_;  // pieces with every vertex on the plane
    bool saw_above_ = false, saw_on_ = false;

    double side(uint64_t v) const;
    void cut(const uint64_t* simplex, bool on_above);
    // The crossing of edge (b, a); at: its end on the plane, or UINT64_MAX.
    uint64_t vertex(uint64_t b, uint64_t a, uint64_t at);
    uint64_t face_code(uint64_t lo, uint64_t hi) const;
    std::vector<uint64_t> welded(const std::vector<uint64_t>& loose) const;
    std::vector<bool> collapsed(const std::vector<uint64_t>& root) const;
    void folds(const std::vector<uint64_t>& root, std::vector<bool>& dropped) const;
    std::vector<uint64_t> pinches(const std::vector<uint64_t>& root, const std::vector<bool>& dropped) const;
    Mesh renumbered(const std::vector<uint64_t>& root, const std::vector<bool>& dropped, const std::vector<uint64_t>& loose) const;
};

}  // namespace isohull::slice_detail
