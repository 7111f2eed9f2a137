#include <isohull/cpu/normals.hpp>

#include <cmath>
#include <stdexcept>

namespace isohull {

std::vector<float> vertex_normals(const ScalarField& field, const Mesh& mesh, double isovalue) {
    const GridShape& s = field.shape;
    if (s.dim != 3 || mesh.dim != 3) throw std::invalid_argument("normals need a 3D grid");
    auto gradient = [&](std::array<int64_t, kMaxGridDim> i, double* g) {
        for (int b = 0; b < 3; ++b) {
            auto lo = i, hi = i;
            if (i[b] > 0) --lo[b];
            if (i[b] + 1 < s.size[b]) ++hi[b];
            const double span = static_cast<double>(hi[b] - lo[b]) * s.spacing[b];
            g[b] = span > 0 ? (field.value(hi) - field.value(lo)) / span : 0.0;
        }
    };
    std::vector<float> normals(mesh.num_vertices() * 3);
    for (size_t v = 0; v < mesh.num_vertices(); ++v) {
        const uint64_t e = mesh.edge_of_vertex[v];
        const int axis = static_cast<int>(e % 3);
        int64_t lin = static_cast<int64_t>(e / 3);
        std::array<int64_t, kMaxGridDim> i{};
        for (int a = 0; a < 3; ++a) {
            i[a] = lin % s.size[a];
            lin /= s.size[a];
        }
        auto j = i;
        ++j[axis];
        const double fa = field.value(i), fb = field.value(j);
        const double t = (isovalue - fa) / (fb - fa);
        double ga[3], gb[3], n[3];
        gradient(i, ga);
        gradient(j, gb);
        double len = 0;
        for (int b = 0; b < 3; ++b) {
            n[b] = -((1 - t) * ga[b] + t * gb[b]);
            len += n[b] * n[b];
        }
        len = std::sqrt(len);
        for (int b = 0; b < 3; ++b) normals[v * 3 + b] = len > 0 ? static_cast<float>(n[b] / len) : 0.0f;
    }
    return normals;
}

}  // namespace isohull
