// The plane-independent index of a run of simplices (layer_index.hpp).
#include "layer_index.hpp"

#include <algorithm>

namespace isohull::slice_detail {

std::array<uint64_t, 2> id_range(const uint64_t* ids, uint64_t begin, uint64_t end) {
    // Four independent chains: one would wait on each min and max before the next.
    uint64_t lo4[4] = {UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX}, hi4[4] = {};
    uint64_t i = begin;
    for (; i + 4 <= end; i += 4)
        for (int k = 0; k < 4; ++k) {
            lo4[k] = std::min(lo4[k], ids[i + k]);
            hi4[k] = std::max(hi4[k], ids[i + k]);
        }
    for (; i < end; ++i) {
        lo4[0] = std::min(lo4[0], ids[i]);
        hi4[0] = std::max(hi4[0], ids[i]);
    }
    return {std::min(std::min(lo4[0], lo4[1]), std::min(lo4[2], lo4[3])), std::max(std::max(hi4[0], hi4[1]), std::max(hi4[2], hi4[3]))};
}

namespace {

// Edges whose ends have the same coordinate along `axis` lie in every plane across it or in
// none, so no slice across it crosses them: they are left unnumbered (kNoEdge).
template <int D>
bool build(const Mesh& mesh, uint64_t begin, uint64_t end, int axis, EdgeMap& map, LayerIndex& x) {
    constexpr int pairs = D * (D - 1) / 2;
    const auto [first, last] = id_range(mesh.simplices.data(), begin * D, end * D);
    const uint64_t n = end - begin;
    if (n == 0 || last - first >= LayerIndex::kOdd || last - first > 8 * n + (uint64_t(1) << 16) || n * pairs >= LayerIndex::kOdd) return false;
    x.first = first;
    x.last = last;
    x.vertices.resize(n * D);
    x.edges.resize(n * pairs);
    x.ends.clear();
    map.prepare(first, last, n);
    const float* along = mesh.positions.data() + axis;
    uint64_t count = 0;
    for (uint64_t s = 0; s < n; ++s) {
        uint64_t sorted[D];
        const int swaps = sort_by_id<D>(mesh.simplices.data() + (begin + s) * D, sorted);
        uint32_t* v = x.vertices.data() + s * D;
        float at[D];
        for (int k = 0; k < D; ++k) {
            v[k] = static_cast<uint32_t>((sorted[k] >> 3) - first);
            at[k] = along[(sorted[k] >> 3) * D];
        }
        v[0] |= swaps % 2 ? LayerIndex::kOdd : 0;
        uint32_t* e = x.edges.data() + s * pairs;
        for (int i = 0, p = 0; i < D; ++i)
            for (int j = i + 1; j < D; ++j, ++p) {
                if (at[i] == at[j]) {
                    e[p] = LayerIndex::kNoEdge;
                    continue;
                }
                bool inserted = false;
                e[p] = static_cast<uint32_t>(map.find_or_add(sorted[i] >> 3, sorted[j] >> 3, count, &inserted));
                if (inserted) x.ends.push_back({v[i] & ~LayerIndex::kOdd, v[j]});
                count += inserted;
            }
    }
    map.clear();
    x.num_edges = count;
    x.crossing_of_edge.assign(count + 1, 0);  // and a spare, for crossings counted out
    x.crossing_of_vertex.assign(last - first + 1, 0);
    x.face_of_edge.assign(count, LayerIndex::kFaceUnknown);
    x.face_of_vertex.assign(last - first + 1, LayerIndex::kFaceUnknown);
    x.grid_edges.clear();
    return true;
}

}  // namespace

bool build_layer_index(const Mesh& mesh, uint64_t begin, uint64_t end, int axis, EdgeMap& map, LayerIndex& index) {
    // Vectors kept: an animation builds an index a layer, into the memory of the one it drops.
    index.dim = 0;
    index.begin = begin;
    index.end = end;
    index.axis = axis;
    bool ok = false;
    switch (mesh.dim) {
        case 2: ok = build<2>(mesh, begin, end, axis, map, index); break;
        case 3: ok = build<3>(mesh, begin, end, axis, map, index); break;
        case 4: ok = build<4>(mesh, begin, end, axis, map, index); break;
        case 5: ok = build<5>(mesh, begin, end, axis, map, index); break;
        case 6: ok = build<6>(mesh, begin, end, axis, map, index); break;
        default: break;
    }
    if (ok) index.dim = mesh.dim;
    return ok;
}

}  // namespace isohull::slice_detail
