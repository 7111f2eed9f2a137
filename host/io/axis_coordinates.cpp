#include <fstream>
#include <sstream>

#include <isohull/io/volume.hpp>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

namespace {

std::vector<double> npy_coordinates(const std::string& path) {
    const Volume v = read_npy(path, {.map = false});
    if (v.shape.dim != 1) fail(path, "coordinates must be a 1-D array, not " + std::to_string(v.shape.dim) + "-D");
    std::vector<double> c(static_cast<size_t>(v.shape.size[0]));
    const ScalarField f = v.field();
    for (int64_t i = 0; i < v.shape.size[0]; ++i) c[static_cast<size_t>(i)] = f.value({i});
    return c;
}

}  // namespace

std::vector<double> read_axis_coordinates(const std::string& path) {
    if (lower_extension(path) == ".npy") return npy_coordinates(path);
    if (file_size(path) > (uint64_t(1) << 30)) fail(path, "more than 1 GiB of coordinates");
    std::ifstream in(path);
    if (!in) fail(path, "cannot open file");
    std::vector<double> c;
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_number;
        line = line.substr(0, line.find('#'));
        for (char& ch : line)
            if (ch == ',') ch = ' ';
        std::stringstream words(line);
        for (std::string w; words >> w;) {
            const auto x = whole_double(w);
            if (!x) fail(path, "line " + std::to_string(line_number) + ": '" + w + "' is not a number");
            c.push_back(*x);
        }
    }
    if (c.empty()) fail(path, "no coordinates");
    return c;
}

}  // namespace isohull
