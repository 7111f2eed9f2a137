#include "frames.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <isohull/io/mesh_writers.hpp>
#include <isohull/mesh_slicer.hpp>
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

std::string lower_extension(const std::string& path) {
    const size_t dot = file_name(path).rfind('.');
    std::string ext = dot == std::string::npos ? "" : file_name(path).substr(dot);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Files written under a temporary folder beside their targets, then moved into place together,
// so that a run failing part-way (a full disk, an unwritable frame) leaves none of them. The
// folder is in the targets' own, so the moves are renames within one file system.
class StagedFiles {
public:
    explicit StagedFiles(const std::string& folder) : folder_(folder) {
        std::string name = folder + ".isohull-frames-XXXXXX";
        if (!::mkdtemp(name.data()))
            throw std::runtime_error((folder.empty() ? std::string(".") : folder) + ": cannot create a temporary folder for the frames: " + std::strerror(errno));
        staging_ = name + "/";
        held_.push_back(std::make_unique<RemovedOnSignal>(name, true));
    }
    ~StagedFiles() {
        std::error_code ignored;
        std::filesystem::remove_all(staging_, ignored);
    }
    StagedFiles(const StagedFiles&) = delete;
    StagedFiles& operator=(const StagedFiles&) = delete;

    // Where target (a file of the folder) is written first.
    std::string path(const std::string& target) const { return staging_ + file_name(target); }
    // Target's staged file goes (with the folder) if the run is interrupted before commit.
    void hold(const std::string& target) { held_.push_back(std::make_unique<RemovedOnSignal>(path(target))); }

    // Runs write, its errors naming the targets rather than their temporary names.
    template <class Write>
    auto named(Write&& write) const {
        try {
            return write();
        } catch (const std::exception& e) {
            std::string message = e.what();
            for (size_t at; (at = message.find(staging_)) != std::string::npos;) message.replace(at, staging_.size(), folder_);
            throw std::runtime_error(message);
        }
    }

    // Moves the targets' files into place, in order; when one cannot be moved, those moved
    // already are removed again (the run's files go all together or not at all).
    void commit(std::span<const std::string> targets) {
        std::vector<std::string> moved;
        for (const std::string& target : targets) {
            if (std::rename(path(target).c_str(), target.c_str()) == 0) {
                moved.push_back(target);
                continue;
            }
            const std::string why = std::strerror(errno);
            for (const std::string& m : moved) std::remove(m.c_str());
            throw std::runtime_error(target + ": cannot move into place: " + why + "; none of the files written");
        }
    }

private:
    std::string folder_, staging_;
    std::vector<std::unique_ptr<RemovedOnSignal>> held_;
};

}  // namespace

double time_on_axis(const GridShape& grid, const std::string& text, const std::string& option) {
    const int d = grid.dim;
    if (d < 2) throw std::invalid_argument(option + ": a " + std::to_string(d) + "D volume has no time axis (the last axis, of 2D or more)");
    const double t = snap_to_grid(grid, d - 1, parse_number(text, option)), t0 = grid.coordinate(d - 1, 0), t1 = grid.coordinate(d - 1, grid.size[d - 1] - 1);
    if (!(t >= std::min(t0, t1) && t <= std::max(t0, t1))) {
        char range[80];
        std::snprintf(range, sizeof range, "%.9g to %.9g", t0, t1);
        throw std::invalid_argument(option + " " + text + " is outside the time range, " + range);
    }
    return t;
}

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

std::string FramePattern::folder() const {
    const size_t slash = prefix_.rfind('/');
    return slash == std::string::npos ? "" : prefix_.substr(0, slash + 1);
}

std::vector<uint8_t> slice_missing(std::span<const uint8_t> missing, const GridShape& grid, double index) {
    if (missing.empty()) return {};
    const int a = grid.dim - 1;
    const uint64_t frame = static_cast<uint64_t>(grid.num_vertices() / grid.size[a]), steps = static_cast<uint64_t>(grid.size[a]);
    const uint64_t below = steps < 2 ? 0 : std::min(static_cast<uint64_t>(std::floor(index)), steps - 2), above = std::min(below + 1, steps - 1);
    std::vector<uint8_t> out(frame);
    for (uint64_t i = 0; i < frame; ++i) out[i] = missing[below * frame + i] | missing[above * frame + i];
    return out;
}

std::vector<double> frames_over(const GridShape& grid, int64_t n) {
    const int a = grid.dim - 1;
    return frame_times(grid.coordinate(a, 0), grid.coordinate(a, grid.size[a] - 1), n);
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
    const GridShape index_grid = slicing_grid(grid, times);
    const std::vector<uint64_t> offsets = layer_offsets(mesh, index_grid);
    const GridShape faces = sliced_grid(grid, d - 1);
    MeshSlicer slicer(options.backend);
    slicer.set_mesh(mesh, index_grid);
    Mesh slice;
    Progress progress("frames", options.quiet);
    std::vector<TimeSlice> out;
    for (size_t k = 0; k < times.size(); ++k) {
        TimeSlice s{.t = times[k], .file = files[k]};
        const auto t0 = std::chrono::steady_clock::now();
        slicer.slice_time(offsets, index_grid.origin[d - 1] + index_time(grid, times[k]), slice);
        s.seconds = seconds_since(t0);
        s.vertices = slice.num_vertices();
        s.simplices = slice.num_simplices();
        if (options.validate) s.report = validate_mesh(slice, faces, slice_missing(options.missing, grid, index_time(grid, times[k])), options.threads);
        const auto t1 = std::chrono::steady_clock::now();
        write_mesh(files[k], slice, {}, {.threads = options.threads});
        s.write_seconds = seconds_since(t1);
        out.push_back(std::move(s));
        progress(k + 1, times.size());
    }
    if (const uint64_t n = slicer.out_of_memory_slices(); n && !options.quiet)
        std::fprintf(stderr, "isohull: note: %s ran out of memory: %llu of %zu slices made on the CPU (the same output)\n", slicer.device_name().c_str(),
                     static_cast<unsigned long long>(n), times.size());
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

bool has_collection(const FramePattern& pattern) { return lower_extension(pattern.file(0)) == ".vtu"; }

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
    const std::vector<double> times = frames_over(grid, n);
    StagedFiles staged(pattern.folder());
    std::vector<std::string> staged_frames, targets;
    for (int64_t k = 0; k < n; ++k) {
        staged_frames.push_back(staged.path(pattern.file(k)));
        for (const std::string& f : mesh_output_files(pattern.file(k))) targets.push_back(f);
    }
    if (has_collection(pattern)) targets.push_back(pattern.collection());  // last: it appears once its frames are there
    for (const std::string& t : targets) staged.hold(t);
    std::vector<TimeSlice> slices = staged.named([&] { return write_time_slices(mesh, grid, times, staged_frames, options); });
    for (int64_t k = 0; k < n; ++k) slices[k].file = pattern.file(k);
    if (has_collection(pattern)) {
        staged.named([&] { write_collection(staged.path(pattern.collection()), slices); });
    }
    staged.commit(targets);
    return slices;
}

void write_numbered_files(const FramePattern& pattern, int64_t n, const std::function<void(int64_t k, const std::string& path)>& write) {
    StagedFiles staged(pattern.folder());
    std::vector<std::string> targets;
    for (int64_t k = 0; k < n; ++k)
        for (const std::string& f : mesh_output_files(pattern.file(k))) targets.push_back(f);
    for (const std::string& t : targets) staged.hold(t);
    for (int64_t k = 0; k < n; ++k) staged.named([&] { write(k, staged.path(pattern.file(k))); });
    staged.commit(targets);
}

void check_slice_output(const std::string& path) {
    std::string ext = path.substr(std::min(path.size(), path.rfind('.')));
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ihmesh") throw std::invalid_argument("--out " + path + ": a time slice is written as a mesh (.ply, .off, .obj, .vtu, .npy), not .ihmesh");
}

void check_numbered_outputs(const FramePattern& pattern, int64_t n, bool with_collection, const std::string& what) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string folder = pattern.folder().empty() ? "." : pattern.folder();
    if (!fs::is_directory(folder, ec)) throw std::invalid_argument("--out " + pattern.file(0) + ": no folder " + folder);
    std::vector<std::string> files;
    for (int64_t k = 0; k < n; ++k)
        for (const std::string& f : mesh_output_files(pattern.file(k))) files.push_back(f);
    if (with_collection) files.push_back(pattern.collection());
    for (const std::string& f : files)
        if (fs::is_directory(f, ec)) throw std::invalid_argument(f + ": is a folder; " + what + " cannot replace it");
}

void check_frame_outputs(const FramePattern& pattern, int64_t n) { check_numbered_outputs(pattern, n, has_collection(pattern), "a frame"); }

std::string frames_summary(const FramePattern& pattern, const std::string& out) { return has_collection(pattern) ? pattern.collection() : out; }

}  // namespace isohull::cli
