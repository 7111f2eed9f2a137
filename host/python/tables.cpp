// isohull.table: a polytope's isosurface table, in full (every labeling, as the binary table
// format holds it) or entry by entry from the patch generator.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>

#include <isohull/tables/builtin.hpp>
#include <isohull/tables/patch.hpp>
#include <isohull/tables/table.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

using namespace isohull::tables;

// Full tables by default up to cube 4's 2^16 entries; on request up to kMaxTabulatedVertices.
constexpr uint32_t kDefaultFullVertices = 16;

struct PyTable {
    Polytope polytope;
    bool pure_hull = false;
    PatchGenerator generator;
    std::optional<Table> full;

    PyTable(Polytope p, bool pure) : polytope(p), pure_hull(pure), generator(std::move(p), PatchOptions{pure}) {}
};

Polytope polytope_of(const std::string& name, int dim, const std::optional<py::array_t<int64_t, py::array::c_style | py::array::forcecast>>& vertices) {
    const PolytopeKind kind = parse_kind(name);
    check_offered_dim(kind, dim);
    if (kind != PolytopeKind::custom) {
        if (vertices) throw std::invalid_argument("vertices are only for the custom polytope");
        return make_polytope(kind, dim);
    }
    if (!vertices) throw std::invalid_argument("a custom polytope needs vertices, an (n, dim) integer array");
    if (vertices->ndim() != 2 || vertices->shape(1) != dim) throw std::invalid_argument("vertices must have shape (n, " + std::to_string(dim) + ")");
    return make_custom_polytope(dim, std::vector<int64_t>(vertices->data(), vertices->data() + vertices->size()));
}

std::unique_ptr<PyTable> make_table(const std::string& name, int dim, bool pure_hull, std::optional<bool> full, const std::optional<int>& threads,
                                    const std::optional<py::array_t<int64_t, py::array::c_style | py::array::forcecast>>& vertices) {
    auto t = std::make_unique<PyTable>(polytope_of(name, dim, vertices), pure_hull);
    const uint32_t n = t->polytope.num_vertices();
    if (full.value_or(n <= kDefaultFullVertices)) {
        if (n > kMaxTabulatedVertices)
            throw std::invalid_argument(t->polytope.description() + " has 2^" + std::to_string(n) + " labelings, too many to tabulate: use full=False and entry(L)");
        const int nthreads = threads_of(threads);
        py::gil_scoped_release unlocked;
        t->full = t->polytope.kind == PolytopeKind::cube && dim <= kMaxBuiltinCubeDim ? builtin_cube_table(dim, pure_hull) : build_table(t->generator, nthreads);
    }
    return t;
}

// A labeling (a Python int, bit v: vertex v positive) as 64-bit words.
std::vector<uint64_t> labeling_of(const py::int_& labeling, uint32_t vertices) {
    const py::int_ zero(0);
    if (labeling < zero) throw std::invalid_argument("a labeling is a non-negative int");
    if (labeling.attr("bit_length")().cast<uint32_t>() > vertices)
        throw std::invalid_argument("labeling " + py::str(static_cast<const py::handle&>(labeling)).cast<std::string>() + " needs more than the polytope's " + std::to_string(vertices) + " vertex bits");
    std::vector<uint64_t> words((vertices + 63) / 64);
    py::object rest = labeling;
    const py::int_ mask(~uint64_t(0)), shift(64);
    for (auto& w : words) {
        w = (rest & mask).cast<uint64_t>();
        rest = rest.attr("__rshift__")(shift);
    }
    return words;
}

py::array_t<uint32_t> entry(const PyTable& t, const py::int_& labeling) {
    const std::vector<uint64_t> words = labeling_of(labeling, t.polytope.num_vertices());
    Patch p;
    {
        py::gil_scoped_release unlocked;
        p = t.full ? t.full->entry(words[0]) : t.generator.patch(words);
    }
    py::array_t<uint32_t> out({static_cast<py::ssize_t>(p.size()), static_cast<py::ssize_t>(t.polytope.dim)});
    std::copy(p.edges.begin(), p.edges.end(), out.mutable_data());
    return out;
}

// The full table's edge indices, (simplices, dim), in its stored width (uint8, 16 or 32).
py::object simplices_of(const py::object& self) {
    const auto& t = self.cast<const PyTable&>();
    if (!t.full) return py::none();
    const Table& f = *t.full;
    const auto width = static_cast<py::ssize_t>(f.header().index_bytes);
    const py::dtype type = width == 1 ? py::dtype::of<uint8_t>() : width == 2 ? py::dtype::of<uint16_t>() : py::dtype::of<uint32_t>();
    return py::array(type, {static_cast<py::ssize_t>(f.num_simplices()), static_cast<py::ssize_t>(f.dim())}, {f.dim() * width, width}, f.index_data(), self);
}

}  // namespace

void bind_tables(py::module_& m) {
    py::class_<PyTable>(m, "Table", "A polytope's isosurface table: see isohull.table")
        .def_property_readonly("polytope", [](const PyTable& t) { return std::string(kind_name(t.polytope.kind)); })
        .def_property_readonly("dim", [](const PyTable& t) { return t.polytope.dim; })
        .def_property_readonly("pure_hull", [](const PyTable& t) { return t.pure_hull; })
        .def_property_readonly("full", [](const PyTable& t) { return t.full.has_value(); })
        .def_property_readonly("num_entries", [](const PyTable& t) { return py::int_(1).attr("__lshift__")(t.polytope.num_vertices()); })
        .def_property_readonly("vertices", [](const PyTable& t) {
            py::array_t<int64_t> out({static_cast<py::ssize_t>(t.polytope.num_vertices()), static_cast<py::ssize_t>(t.polytope.dim)});
            std::copy(t.polytope.coords.begin(), t.polytope.coords.end(), out.mutable_data());
            return out;
        })
        .def_property_readonly("edges", [](const PyTable& t) {
            py::array_t<uint32_t> out({static_cast<py::ssize_t>(t.polytope.edges.size()), py::ssize_t(2)});
            for (size_t e = 0; e < t.polytope.edges.size(); ++e) out.mutable_at(e, 0) = t.polytope.edges[e].first, out.mutable_at(e, 1) = t.polytope.edges[e].second;
            return out;
        })
        .def_property_readonly("offsets", [](const py::object& self) -> py::object {
            const auto& t = self.cast<const PyTable&>();
            if (!t.full) return py::none();
            const auto o = t.full->offsets();
            return py::array_t<uint32_t>({static_cast<py::ssize_t>(o.size())}, {py::ssize_t(4)}, o.data(), self);
        })
        .def_property_readonly("simplices", &simplices_of)
        .def("entry", &entry, py::arg("labeling"))
        .def("__repr__", [](const PyTable& t) {
            return "<isohull.Table " + t.polytope.description() + (t.pure_hull ? ", pure hull" : "") + (t.full ? ", full" : ", by entry") + ">";
        });
    m.def("_table", &make_table, py::arg("polytope"), py::arg("dim"), py::arg("pure_hull"), py::arg("full"), py::arg("threads"), py::arg("vertices"));
}

}  // namespace isohull::python
