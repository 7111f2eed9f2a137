// One isosurface patch: the canonical convex-hull construction for a labeled polytope.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <isohull/tables/polytope.hpp>

namespace isohull::tables {

struct PatchOptions {
    // The pure construction everywhere. By default (false) a cube whose only positive vertices
    // are two opposite corners takes its complement's patch instead (see README, "Tables").
    bool pure_hull = false;
};

// The (d-1)-simplices of one patch, each as d polytope edge indices (Polytope::edges), the
// patch vertex on an edge being its crossing point. Orientation: for a simplex (e_0..e_{d-1})
// with points p_0..p_{d-1}, det(p_1 - p_0, ..., p_{d-1} - p_0, n) > 0 for the normal n that
// points out of the positive region, towards the negative vertices (in 3D: (p1-p0) x (p2-p0)
// points to the negative side). Simplices are sorted by their sorted edge tuples; within a
// simplex the edges ascend except that the last two are swapped when orientation demands.
struct Patch {
    int dim = 0;
    std::vector<uint32_t> edges;  // dim per simplex

    size_t size() const { return dim ? edges.size() / dim : 0; }
    std::span<const uint32_t> simplex(size_t i) const { return {edges.data() + i * dim, static_cast<size_t>(dim)}; }
    friend bool operator==(const Patch&, const Patch&) = default;
};

// Receives patch i of a batch as its edge list (Patch::edges), valid during the call.
using PatchSink = std::function<void(size_t i, std::span<const uint32_t> edges)>;

// Labelings are bit sets over the polytope's vertices: bit v (word v / 64, bit v % 64) set
// means vertex v is positive (value >= isovalue).
class PatchGenerator {
public:
    explicit PatchGenerator(Polytope polytope, PatchOptions options = {});
    ~PatchGenerator();
    PatchGenerator(PatchGenerator&&) noexcept;
    PatchGenerator& operator=(PatchGenerator&&) noexcept;

    const Polytope& polytope() const;
    const PatchOptions& options() const;
    size_t labeling_words() const;  // 64-bit words in a labeling

    // Thread-safe (each thread keeps its own scratch space).
    Patch patch(std::span<const uint64_t> labeling) const;
    Patch patch(uint64_t labeling) const;  // polytopes with at most 64 vertices

    // Many labelings at once (polytopes with at most 64 vertices), the same patches as patch()
    // one by one: labelings whose W+ candidates agree in a prefix of the insertion order
    // share the hull of those points. Labelings that agree on prefix_vertices() (the
    // vertices of lowest last coordinate) share at least the points there, which come first.
    std::vector<Patch> patches(std::span<const uint64_t> labelings) const;
    void patches(std::span<const uint64_t> labelings, const PatchSink& sink) const;  // in no particular order
    uint64_t prefix_vertices() const;

    // True for the labelings that take their complement's patch under the default options.
    bool takes_complement(std::span<const uint64_t> labeling) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull::tables
