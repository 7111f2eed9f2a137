#include <isohull/core/grid.hpp>

#include <cstring>
#include <stdexcept>
#include <string>

namespace isohull {

std::string_view scalar_type_name(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return "u8";
        case ScalarType::i8: return "i8";
        case ScalarType::u16: return "u16";
        case ScalarType::i16: return "i16";
        case ScalarType::u32: return "u32";
        case ScalarType::i32: return "i32";
        case ScalarType::f32: return "f32";
        case ScalarType::f64: return "f64";
    }
    return "?";
}

size_t scalar_type_size(ScalarType t) {
    return visit_scalar_type(t, []<class C>() { return sizeof(C); });
}

int64_t GridShape::num_vertices() const {
    int64_t n = 1;
    for (int a = 0; a < dim; ++a) n *= size[a];
    return n;
}

int64_t GridShape::num_cells() const {
    int64_t n = 1;
    for (int a = 0; a < dim; ++a) {
        if (size[a] < 2) return 0;
        n *= size[a] - 1;
    }
    return n;
}

void check_grid_shape(const GridShape& shape) {
    if (shape.dim < 1 || shape.dim > kMaxGridDim)
        throw std::invalid_argument("grid dimension " + std::to_string(shape.dim) + " out of range (1 to " + std::to_string(kMaxGridDim) + ")");
    for (int a = 0; a < shape.dim; ++a)
        if (shape.size[a] < 1) throw std::invalid_argument("grid axis " + std::to_string(a) + " has no vertices");
}

ScalarField ScalarField::dense(const GridShape& shape, ScalarType type, const void* data) {
    check_grid_shape(shape);
    ScalarField f;
    f.shape = shape;
    f.type = type;
    f.data = data;
    int64_t s = 1;
    for (int a = 0; a < shape.dim; ++a) {
        f.stride[a] = s;
        s *= shape.size[a];
    }
    return f;
}

double ScalarField::value(const std::array<int64_t, kMaxGridDim>& index) const {
    int64_t offset = 0;
    for (int a = 0; a < shape.dim; ++a) offset += index[a] * stride[a];
    const auto* p = static_cast<const unsigned char*>(data) + offset * static_cast<int64_t>(scalar_type_size(type));
    return visit_scalar_type(type, [&]<class C>() {
        C v;
        std::memcpy(&v, p, sizeof v);
        return static_cast<double>(v);
    });
}

}  // namespace isohull
