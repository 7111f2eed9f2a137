// A time series of volumes stacked into one volume with time as its last (slowest) axis.
#include <glob.h>

#include <atomic>
#include <cstring>
#include <memory>

#include <isohull/io/volume.hpp>
#include <isohull/support/piece_pool.hpp>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

namespace {

std::string shape_text(const GridShape& s) {
    std::string t;
    for (int a = 0; a < s.dim; ++a) {
        if (a) t += 'x';
        t += std::to_string(s.size[a]);
    }
    return t;
}

// The frame's samples, dense with axis 0 fastest, at `out` (a Fortran-order .npy has other strides).
void copy_dense(const Volume& v, std::byte* out) {
    const size_t w = scalar_type_size(v.type);
    bool dense = true;
    int64_t st = 1;
    for (int a = 0; a < v.shape.dim; ++a) dense = dense && v.stride[a] == st, st *= v.shape.size[a];
    if (dense) {
        std::memcpy(out, v.data.data(), v.data.size());
        return;
    }
    std::array<int64_t, kMaxGridDim> i{};
    const int64_t n = v.shape.num_vertices();
    for (int64_t k = 0; k < n; ++k) {
        int64_t offset = 0;
        for (int a = 0; a < v.shape.dim; ++a) offset += i[a] * v.stride[a];
        std::memcpy(out + k * w, v.data.data() + offset * w, w);
        for (int a = 0; a < v.shape.dim && ++i[a] == v.shape.size[a]; ++a) i[a] = 0;
    }
}

void check_like_first(const std::string& path, const Volume& v, const Volume& first, const std::string& first_path) {
    bool same = v.shape.dim == first.shape.dim && v.type == first.type;
    for (int a = 0; same && a < v.shape.dim; ++a)
        same = v.shape.size[a] == first.shape.size[a] && v.shape.spacing[a] == first.shape.spacing[a] &&
               v.shape.origin[a] == first.shape.origin[a] && v.shape.coordinates[a] == first.shape.coordinates[a];
    if (!same)
        fail(path, "a " + shape_text(v.shape) + " " + std::string(scalar_type_name(v.type)) + " frame, unlike the " + shape_text(first.shape) +
                       " " + std::string(scalar_type_name(first.type)) + " of " + first_path + " (frames must match in size, type and placement)");
}

}  // namespace

std::vector<std::string> time_series_files(const std::string& pattern) {
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    std::vector<std::string> files(g.gl_pathv, g.gl_pathv + g.gl_pathc);  // glob sorts them by name
    ::globfree(&g);
    if (rc == GLOB_NOMATCH || files.empty()) fail(pattern, "no files match");
    if (rc != 0) fail(pattern, "cannot list the files");
    return files;
}

Volume read_time_series(const std::vector<std::string>& files, const std::vector<double>& times, const ReadOptions& options) {
    if (files.empty()) throw std::invalid_argument("a time series needs at least one file");
    if (!times.empty() && times.size() != files.size())
        throw std::invalid_argument("--times: " + std::to_string(times.size()) + " times for " + std::to_string(files.size()) + " frames");
    ReadOptions frame_options = options;
    frame_options.progress = {};
    frame_options.threads = 1;
    frame_options.layers = {};  // the series' layers are its frames
    const Volume first = read_volume(files[0], {}, "", frame_options);
    if (first.shape.dim + 1 > kMaxGridDim)
        fail(files[0], std::to_string(first.shape.dim) + "-D frames: a time series of them would have more than " + std::to_string(kMaxGridDim) + " axes");
    std::vector<int64_t> dims(first.shape.size.begin(), first.shape.size.begin() + first.shape.dim);
    dims.push_back(static_cast<int64_t>(files.size()));
    Volume v;
    v.type = first.type;
    v.shape = checked_shape(files[0] + " and the rest of the series", dims, v.type);
    for (int a = 0; a < first.shape.dim; ++a) {
        v.shape.origin[a] = first.shape.origin[a];
        v.shape.spacing[a] = first.shape.spacing[a];
        v.shape.coordinates[a] = first.shape.coordinates[a];
    }
    v.shape.coordinates[first.shape.dim] = times;
    dense_strides(v);
    const uint64_t frame_bytes = byte_count(first);
    // ReadOptions::layers: those frames alone (the first is read all the same, for its shape).
    const int64_t n = static_cast<int64_t>(files.size());
    std::pair<int64_t, int64_t> held{0, n - 1};
    if (const auto layers = wanted_layers(files[0] + " and the rest of the series", v, options)) {
        held = *layers;
        v.first_layer = v.data_first_layer = held.first;
        v.held_layers = held.second - held.first + 1;
    }
    const uint64_t count = static_cast<uint64_t>(held.second - held.first + 1);
    v.data = VolumeData::allocate(frame_bytes * count, "the time series of " + std::to_string(count) + " files");
    std::byte* out = v.data.writable();
    if (held.first == 0) copy_dense(first, out);
    // Frames go to the threads whole: each one reads (or maps) its file and copies it in place.
    std::atomic<int64_t> done{1};
    PiecePool pool(PiecePool::threads_for(options.threads, static_cast<int64_t>(files.size())));
    pool.run(n - 1, [&](int64_t begin, int64_t end, bool calling_thread) {
        for (int64_t k = begin + 1; k < end + 1; ++k) {
            if (k < held.first || k > held.second) continue;
            const Volume frame = read_volume(files[static_cast<size_t>(k)], {}, "", frame_options);
            check_like_first(files[static_cast<size_t>(k)], frame, first, files[0]);
            copy_dense(frame, out + static_cast<uint64_t>(k - held.first) * frame_bytes);
            if (!frame.data.intact()) fail(files[static_cast<size_t>(k)], "the file shrank while it was read");
            const int64_t now = ++done;
            if (calling_thread && options.progress) options.progress(now, static_cast<int64_t>(files.size()));
        }
    });
    // The other threads may have read every frame: the end is reported here.
    if (options.progress) options.progress(static_cast<int64_t>(files.size()), static_cast<int64_t>(files.size()));
    if (!first.data.intact()) fail(files[0], "the file shrank while it was read");
    try {
        check_grid_shape(v.shape);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--times: ") + e.what());
    }
    if (options.progress) options.progress(static_cast<int64_t>(files.size()), static_cast<int64_t>(files.size()));
    return v;
}

}  // namespace isohull
