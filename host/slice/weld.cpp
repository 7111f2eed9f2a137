// The end of a slice: the crossings at vertices on the plane welded sheet by sheet, kept apart
// where welding would pinch the slice, folds cancelled, vertices renumbered.
#include "slicer.hpp"

#include <algorithm>

namespace isohull::slice_detail {

namespace {

// The first n ids in increasing order (insertion: n is at most 5, and std::sort on a prefix
// of a small array draws a false -Warray-bounds from GCC 12).
template <class Ids>
void sort_prefix(Ids& ids, int n) {
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && ids[b - 1] > ids[b]; --b) std::swap(ids[b - 1], ids[b]);
}

// Whether faces [begin, end) of `links` (k vertices each) are one piece through their shared
// (k-1)-faces.
template <class Links>
bool connected(const Links& links, size_t begin, size_t end, int k) {
    const size_t count = end - begin;
    std::vector<size_t> root(count);
    for (size_t i = 0; i < count; ++i) root[i] = i;
    auto find = [&](size_t x) {
        while (root[x] != x) x = root[x] = root[root[x]];
        return x;
    };
    std::vector<std::pair<std::array<uint64_t, kMaxGridDim - 1>, size_t>> sub;
    for (size_t i = 0; i < count; ++i)
        for (int omit = 0; omit < k; ++omit) {
            std::array<uint64_t, kMaxGridDim - 1> f;
            f.fill(UINT64_MAX);
            for (int m = 0, c = 0; m < k; ++m)
                if (m != omit) f[c++] = links[begin + i].second[m];
            sub.emplace_back(f, i);
        }
    std::sort(sub.begin(), sub.end());
    size_t parts = count;
    for (size_t i = 1; i < sub.size(); ++i) {
        if (sub[i].first != sub[i - 1].first) continue;
        const size_t a = find(sub[i].second), b = find(sub[i - 1].second);
        if (a != b) root[std::max(a, b)] = std::min(a, b), --parts;
    }
    return parts <= 1;
}

}  // namespace

// Welding the crossings at the vertices on the plane (each simplex joins those it holds: one
// slice vertex a sheet through the vertex) can pinch the slice where the surface has a saddle
// there; the vertices at such pinches stay apart, one slice vertex a crossed edge at the same
// position, which is the perturbed plane's topology.
void Slicer::finish() {
    if (s_.welds.empty() && s_.on_pieces.empty()) return;  // nothing to weld or fold
    std::vector<uint64_t> loose;  // vertices on the plane whose crossings stay apart, sorted
    for (;;) {
        const std::vector<uint64_t> root = welded(loose);
        std::vector<bool> dropped = collapsed(root);
        folds(root, dropped);
        const std::vector<uint64_t> pinched = pinches(root, dropped);
        if (pinched.empty()) {
            renumber(root, dropped, loose, s_.kept);
            std::swap(out_, s_.kept);
            return;
        }
        loose.insert(loose.end(), pinched.begin(), pinched.end());
        std::sort(loose.begin(), loose.end());
        loose.erase(std::unique(loose.begin(), loose.end()), loose.end());
    }
}

// Each crossing's representative: the least crossing it is welded to.
std::vector<uint64_t> Slicer::welded(const std::vector<uint64_t>& loose) const {
    std::vector<uint64_t> root(out_.num_vertices());
    for (uint64_t i = 0; i < root.size(); ++i) root[i] = i;
    auto find = [&](uint64_t x) {
        while (root[x] != x) x = root[x] = root[root[x]];
        return x;
    };
    for (const Weld& w : s_.welds) {
        if (std::binary_search(loose.begin(), loose.end(), w.at)) continue;
        const uint64_t ra = find(w.a), rb = find(w.b);
        root[std::max(ra, rb)] = std::min(ra, rb);
    }
    for (uint64_t i = 0; i < root.size(); ++i) root[i] = find(i);
    return root;
}

// The pieces with a vertex twice once their crossings are welded.
std::vector<bool> Slicer::collapsed(const std::vector<uint64_t>& root) const {
    const int n = d_ - 1;
    std::vector<bool> dropped(out_.num_simplices(), false);
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int a = 0; a < n && !dropped[s]; ++a)
            for (int b = a + 1; b < n; ++b) dropped[s] = dropped[s] || root[out_.simplices[s * n + a]] == root[out_.simplices[s * n + b]];
    return dropped;
}

// Pieces with every vertex on the plane lie in a mesh face there; from both sides of a fold
// along the plane they come twice, and pairs cancel (an odd one out stays).
void Slicer::folds(const std::vector<uint64_t>& root, std::vector<bool>& dropped) const {
    const int n = d_ - 1;
    std::vector<std::pair<std::array<uint64_t, kMaxGridDim - 1>, uint64_t>> faces;
    for (uint64_t piece : s_.on_pieces) {
        if (dropped[piece]) continue;
        std::array<uint64_t, kMaxGridDim - 1> ids;
        ids.fill(UINT64_MAX);
        for (int m = 0; m < n; ++m) ids[m] = root[out_.simplices[piece * n + m]];
        std::sort(ids.begin(), ids.end());
        faces.emplace_back(ids, piece);
    }
    std::sort(faces.begin(), faces.end());
    for (size_t i = 0; i < faces.size();) {
        size_t j = i + 1;
        while (j < faces.size() && faces[j].first == faces[i].first) ++j;
        for (size_t k = (j - i) % 2; j - i > 1 && k < j - i; ++k) dropped[faces[i + k].second] = true;
        i = j;
    }
}

// The vertices on the plane whose welded crossings pinch the kept pieces: a ridge in more than
// two pieces, or (pieces of three vertices or more) a link in several parts.
std::vector<uint64_t> Slicer::pinches(const std::vector<uint64_t>& root, const std::vector<bool>& dropped) const {
    const int n = d_ - 1;
    std::vector<uint32_t> size(root.size(), 0);
    for (uint64_t r : root) ++size[r];
    using Face = std::array<uint64_t, kMaxGridDim - 1>;
    std::vector<std::pair<Face, uint64_t>> ridges;  // (ridge, welded vertex it leaves out)
    for (uint64_t s = 0; s < out_.num_simplices(); ++s) {
        if (dropped[s]) continue;
        Face ids;
        ids.fill(UINT64_MAX);
        bool welded = false;
        for (int m = 0; m < n; ++m) welded |= size[ids[m] = root[out_.simplices[s * n + m]]] > 1;
        if (!welded) continue;
        sort_prefix(ids, n);
        for (int omit = 0; omit < n; ++omit) {
            Face r = ids;
            std::rotate(r.begin() + omit, r.begin() + omit + 1, r.begin() + n);
            r[n - 1] = UINT64_MAX;
            ridges.emplace_back(r, ids[omit]);
        }
    }
    std::sort(ridges.begin(), ridges.end());
    std::vector<uint64_t> pinched;
    auto pinch = [&](uint64_t v) {
        if (size[v] > 1) pinched.push_back(s_.at[v]);
    };
    for (size_t i = 0; i < ridges.size();) {
        size_t j = i + 1;
        while (j < ridges.size() && ridges[j].first == ridges[i].first) ++j;
        if (j - i > 2)
            for (int m = 0; m + 1 < n; ++m) pinch(ridges[i].first[m]);
        i = j;
    }
    if (n >= 3) {
        // Each welded vertex's link: the ridges leaving it out, joined through shared faces.
        std::vector<std::pair<uint64_t, Face>> links;
        for (const auto& [r, v] : ridges)
            if (size[v] > 1) links.emplace_back(v, r);
        std::sort(links.begin(), links.end());
        for (size_t i = 0; i < links.size();) {
            size_t j = i + 1;
            while (j < links.size() && links[j].first == links[i].first) ++j;
            if (!connected(links, i, j, n - 1)) pinch(links[i].first);
            i = j;
        }
    }
    return pinched;
}

// The kept pieces over the welded vertices, in the order of their first crossings (a class's
// root is its first). A crossing at a vertex that stays apart names its own mesh edge's face.
void Slicer::renumber(const std::vector<uint64_t>& root, const std::vector<bool>& dropped, const std::vector<uint64_t>& loose, Mesh& kept) const {
    const int n = d_ - 1;
    std::vector<uint64_t> to(out_.num_vertices(), UINT64_MAX);
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int m = 0; m < n && !dropped[s]; ++m) to[root[out_.simplices[s * n + m]]] = 0;
    kept.dim = n;
    kept.positions.clear();
    kept.simplices.clear();
    kept.edge_of_vertex.clear();
    for (uint64_t from = 0; from < to.size(); ++from) {
        if (to[from] == UINT64_MAX) continue;
        to[from] = kept.num_vertices();
        kept.positions.insert(kept.positions.end(), out_.positions.begin() + from * n, out_.positions.begin() + (from + 1) * n);
        const bool apart = s_.at[from] != UINT64_MAX && std::binary_search(loose.begin(), loose.end(), s_.at[from]);
        kept.edge_of_vertex.push_back(apart ? face_code(s_.keys[from].lo, s_.keys[from].hi) : out_.edge_of_vertex[from]);
    }
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int m = 0; m < n && !dropped[s]; ++m) kept.simplices.push_back(to[root[out_.simplices[s * n + m]]]);
}

}  // namespace isohull::slice_detail
