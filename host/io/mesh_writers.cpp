#include <isohull/io/mesh_writers.hpp>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <isohull/support/atomic_write.hpp>

#include "io_support.hpp"

namespace isohull {

using io_detail::lower_extension;

namespace {

std::string npy_base(const std::string& path) { return path.substr(0, path.size() - 4); }

void put_float(std::ostream& out, float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));  // round-trips a float
    out << buf;
}

// The first n coordinates of vertex v, space-separated; 0 past the mesh's dimension (for the
// formats that always hold three).
void put_point(std::ostream& out, const Mesh& m, size_t v, int n) {
    for (int j = 0; j < n; ++j) {
        if (j) out << ' ';
        put_float(out, j < m.dim ? m.positions[v * m.dim + j] : 0.0f);
    }
}

// Simplex s's vertex indices, space-separated.
void put_simplex(std::ostream& out, const Mesh& m, size_t s) {
    for (int j = 0; j < m.dim; ++j) out << (j ? " " : "") << m.simplices[s * m.dim + j];
}

void write_ply(std::ostream& out, const Mesh& m, const std::vector<float>& normals) {
    out << "ply\nformat binary_little_endian 1.0\ncomment isohull\nelement vertex " << m.num_vertices()
        << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (!normals.empty()) out << "property float nx\nproperty float ny\nproperty float nz\n";
    out << "element face " << m.num_simplices() << "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        out.write(reinterpret_cast<const char*>(&m.positions[v * 3]), 12);
        if (!normals.empty()) out.write(reinterpret_cast<const char*>(&normals[v * 3]), 12);
    }
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        char rec[13];
        rec[0] = 3;
        for (int j = 0; j < 3; ++j) {
            const auto i = static_cast<uint32_t>(m.simplices[s * 3 + j]);
            std::memcpy(rec + 1 + 4 * j, &i, 4);
        }
        out.write(rec, 13);
    }
}

void write_obj(std::ostream& out, const Mesh& m, const std::vector<float>& normals) {
    out << "# isohull\n";
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        out << "v ";
        put_point(out, m, v, 3);
        out << '\n';
    }
    for (size_t v = 0; v < normals.size() / 3; ++v) {
        out << "vn";
        for (int j = 0; j < 3; ++j) out << ' ', put_float(out, normals[v * 3 + j]);
        out << '\n';
    }
    const char* kind = m.dim == 2 ? "l" : "f";
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        out << kind;
        for (int j = 0; j < m.dim; ++j) {
            const uint64_t i = m.simplices[s * m.dim + j] + 1;
            out << ' ' << i;
            if (!normals.empty()) out << "//" << i;
        }
        out << '\n';
    }
}

void write_off(std::ostream& out, const Mesh& m) {
    if (m.dim == 3) out << "OFF\n";
    else if (m.dim == 4) out << "4OFF\n";
    else out << "nOFF\n" << m.dim << '\n';
    out << m.num_vertices() << ' ' << m.num_simplices() << " 0\n";
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        put_point(out, m, v, m.dim);
        out << '\n';
    }
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        out << m.dim << ' ';
        put_simplex(out, m, s);
        out << '\n';
    }
}

void write_vtu(std::ostream& out, const Mesh& m) {
    // VTK cells by vertex count: vertex, line, triangle, tetrahedron; larger simplices as
    // poly-vertex cells (VTK has no 4-simplex).
    const int cell_type = m.dim == 1 ? 1 : m.dim == 2 ? 3 : m.dim == 3 ? 5 : m.dim == 4 ? 10 : 2;
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << m.num_vertices() << "\" NumberOfCells=\"" << m.num_simplices() << "\">\n";
    if (m.dim > 3) {
        out << "<PointData>\n";
        for (int j = 3; j < m.dim; ++j) {
            out << "<DataArray type=\"Float32\" Name=\"coordinate" << j << "\" format=\"ascii\">\n";
            for (size_t v = 0; v < m.num_vertices(); ++v) put_float(out, m.positions[v * m.dim + j]), out << '\n';
            out << "</DataArray>\n";
        }
        out << "</PointData>\n";
    }
    out << "<Points>\n<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        put_point(out, m, v, 3);
        out << '\n';
    }
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        put_simplex(out, m, s);
        out << '\n';
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (size_t s = 0; s < m.num_simplices(); ++s) out << (s + 1) * m.dim << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (size_t s = 0; s < m.num_simplices(); ++s) out << cell_type << '\n';
    out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

void write_npy(std::ostream& out, const char* descr, size_t rows, int cols, const void* data, size_t bytes) {
    std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                         std::to_string(cols) + "), }";
    const size_t total = 10 + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    const auto len = static_cast<uint16_t>(header.size());
    out.write("\x93NUMPY\x01\x00", 8);
    out.write(reinterpret_cast<const char*>(&len), 2);
    out << header;
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

}  // namespace

std::vector<std::string> mesh_output_files(const std::string& path) {
    if (lower_extension(path) == ".npy") return {npy_base(path) + ".vertices.npy", npy_base(path) + ".simplices.npy"};
    return {path};
}

void write_mesh(const std::string& path, const Mesh& m, const std::vector<float>& normals) {
    const std::string ext = lower_extension(path);
    if (!normals.empty() && (m.dim != 3 || normals.size() != m.num_vertices() * 3)) throw std::invalid_argument("normals need a 3D mesh, 3 per vertex");
    if (!normals.empty() && ext != ".ply" && ext != ".obj") throw std::runtime_error(path + ": normals are written to .ply and .obj only");
    if (ext == ".ply") {
        if (m.dim != 3) throw std::runtime_error(path + ": .ply holds 3D triangle meshes; this mesh is " + std::to_string(m.dim) + "D (use .off, .vtu or .npy)");
        if (m.num_vertices() > UINT32_MAX) throw std::runtime_error(path + ": more than 2^32 vertices for .ply's 32-bit indices");
        write_file_atomically(path, [&](std::ostream& out) { write_ply(out, m, normals); });
    } else if (ext == ".obj") {
        if (m.dim != 2 && m.dim != 3) throw std::runtime_error(path + ": .obj holds 2D or 3D meshes; this mesh is " + std::to_string(m.dim) + "D (use .off, .vtu or .npy)");
        write_file_atomically(path, [&](std::ostream& out) { write_obj(out, m, normals); });
    } else if (ext == ".off") {
        write_file_atomically(path, [&](std::ostream& out) { write_off(out, m); });
    } else if (ext == ".vtu") {
        write_file_atomically(path, [&](std::ostream& out) { write_vtu(out, m); });
    } else if (ext == ".npy") {
        const auto files = mesh_output_files(path);
        write_file_atomically(files[0], [&](std::ostream& out) {
            write_npy(out, "<f4", m.num_vertices(), m.dim, m.positions.data(), m.positions.size() * sizeof(float));
        });
        write_file_atomically(files[1], [&](std::ostream& out) {
            write_npy(out, "<u8", m.num_simplices(), m.dim, m.simplices.data(), m.simplices.size() * sizeof(uint64_t));
        });
    } else {
        throw std::runtime_error(path + ": unknown output format '" + ext + "' (.ply, .obj, .off, .vtu, .npy)");
    }
}

}  // namespace isohull
