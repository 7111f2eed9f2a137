#include "frames.hpp"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include <isohull/io/mesh_writers.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/support/atomic_write.hpp>
#include "parse.hpp"
#include "progress.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}

std::string file_name(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

FramePattern::FramePattern(const std::string& pattern) {
    auto bad = [&](const std::string& why) { return std::invalid_argument("--out '" + pattern + "': " + why); };
    int conversions = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        std::string& part = conversions ? suffix_ : prefix_;
        if (pattern[i] != '%') {
            part += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            part += '%';
            ++i;
            continue;
        }
        size_t j = i + 1;
        zero_pad_ = j < pattern.size() && pattern[j] == '0';
        int width = 0;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 100) width = width * 10 + (pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd') throw bad("the frame number takes a %d or %0Nd conversion, nothing else");
        width_ = width;
        ++conversions;
        i = j;
    }
    if (conversions != 1) throw bad("give one frame number conversion (%d or %0Nd), not " + std::to_string(conversions));
    if (suffix_.find('/') != std::string::npos) throw bad("the frame number goes in the file name, not in a folder's");
}

std::string FramePattern::file(int64_t k) const {
    std::string number = std::to_string(k);
    if (static_cast<int>(number.size()) < width_) number.insert(0, width_ - number.size(), zero_pad_ ? '0' : ' ');
    return prefix_ + number + suffix_;
}

std::string FramePattern::collection() const {
    std::string base = prefix_;
    while (!base.empty() && (base.back() == '_' || base.back() == '-')) base.pop_back();
    if (base.empty() || base.back() == '/') base += "frames";
    return base + ".pvd";
}

std::vector<double> frame_times(double first, double last, int64_t n) {
    std::vector<double> times;
    for (int64_t k = 0; k < n; ++k) times.push_back(n == 1 ? first : k == n - 1 ? last : first + (last - first) * double(k) / double(n - 1));
    return times;
}

std::vector<TimeSlice> write_time_slices(const Mesh& mesh, const GridShape& grid, std::span<const double> times,
                                         std::span<const std::string> files, const TimeSliceOptions& options) {
    const int d = grid.dim;
    if (d < 2) throw std::invalid_argument("a " + std::to_string(d) + "D volume has no time axis to slice across (the last axis, of 2D or more)");
    const std::vector<uint64_t> offsets = layer_offsets(mesh, grid);
    const GridShape faces = sliced_grid(grid, d - 1);
    SliceWorkspace workspace;
    Mesh slice;
    Progress progress("frames", options.quiet);
    std::vector<TimeSlice> out;
    for (size_t k = 0; k < times.size(); ++k) {
        TimeSlice s{.t = times[k], .file = files[k]};
        const auto t0 = std::chrono::steady_clock::now();
        slice_time(mesh, grid, offsets, snap_to_grid(grid, d - 1, times[k]), slice, workspace);
        s.seconds = seconds_since(t0);
        s.vertices = slice.num_vertices();
        s.simplices = slice.num_simplices();
        if (options.validate) s.report = validate_mesh(slice, faces);
        const auto t1 = std::chrono::steady_clock::now();
        write_mesh(files[k], slice, {}, {.threads = options.threads});
        s.write_seconds = seconds_since(t1);
        out.push_back(std::move(s));
        progress(k + 1, times.size());
    }
    return out;
}

void write_collection(const std::string& path, std::span<const TimeSlice> slices) {
    write_file_atomically(path, [&](std::ostream& out) {
        out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
        char t[40];
        for (const TimeSlice& s : slices) {
            std::snprintf(t, sizeof t, "%.9g", s.t);
            out << "    <DataSet timestep=\"" << t << "\" file=\"" << xml_escape(file_name(s.file)) << "\"/>\n";
        }
        out << "  </Collection>\n</VTKFile>\n";
    });
}

std::string first_failure(std::span<const TimeSlice> slices) {
    for (const TimeSlice& s : slices)
        if (s.report && !s.report->ok()) return s.file + ": " + s.report->problem;
    return "";
}

std::string slice_json(const TimeSlice& s) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "\"t\":%.17g,\"file\":\"%s\",\"vertices\":%zu,\"simplices\":%zu,\"slice_seconds\":%.6f", s.t,
                  json_escape(s.file).c_str(), s.vertices, s.simplices, s.seconds);
    std::string json = buf;
    if (const MeshReport* m = s.report ? &*s.report : nullptr) {
        std::snprintf(buf, sizeof buf,
                      ",\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,\"boundary_ridges\":%lld,"
                      "\"euler_characteristic\":%lld",
                      m->simplicial_complex ? "true" : "false", m->pseudo_manifold && m->vertex_links ? "true" : "false", m->oriented ? "true" : "false",
                      m->boundary_on_grid_boundary ? "true" : "false", static_cast<long long>(m->boundary_ridges),
                      static_cast<long long>(m->euler_characteristic));
        json += buf;
    }
    return json;
}

std::vector<TimeSlice> write_frames(const Mesh& mesh, const GridShape& grid, int64_t n, const FramePattern& pattern,
                                    const TimeSliceOptions& options) {
    const int d = grid.dim;
    if (d < 2) throw std::invalid_argument("--frames: a " + std::to_string(d) + "D volume has no time axis (the last axis, of 2D or more)");
    const std::vector<double> times = frame_times(grid.coordinate(d - 1, 0), grid.coordinate(d - 1, grid.size[d - 1] - 1), n);
    std::vector<std::string> files;
    for (int64_t k = 0; k < n; ++k) files.push_back(pattern.file(k));
    const std::vector<TimeSlice> slices = write_time_slices(mesh, grid, times, files, options);
    write_collection(pattern.collection(), slices);
    return slices;
}

void check_slice_output(const std::string& path) {
    std::string ext = path.substr(std::min(path.size(), path.rfind('.')));
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ihmesh") throw std::invalid_argument("--out " + path + ": a time slice is written as a mesh (.ply, .off, .obj, .vtu, .npy), not .ihmesh");
}

}  // namespace isohull::cli
