// What the fuzz targets share: one scratch folder per process (in /dev/shm where there is one,
// removed at exit) holding the files a reader is given, rewritten in place for each input, and
// a walk over a volume's samples that lets ASan see every byte the reader says it holds.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

#include <isohull/io/volume.hpp>

namespace isohull::fuzz {

inline const std::filesystem::path& scratch_dir() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
        std::filesystem::path d = base / ("isohull-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(d);
        static const std::string keep = d.string();
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(keep, ec);
        });
        return d;
    }();
    return dir;
}

// The file `name` in the scratch folder, holding exactly `bytes`.
inline std::string scratch_file(const std::string& name, std::string_view bytes) {
    const std::string path = (scratch_dir() / name).string();
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) std::abort();
    for (size_t done = 0; done < bytes.size();) {
        const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) std::abort();
        done += static_cast<size_t>(n);
    }
    close(fd);
    return path;
}

// Every sample the volume's shape and strides name must lie in its data: reads each one (ASan
// reports a read past a buffer; a mapping past its end faults) and aborts when the
// extent the strides reach is larger than the data.
inline uint64_t touch_samples(const Volume& v) {
    const GridShape& s = v.shape;
    const size_t size = scalar_type_size(v.type);
    int64_t last = 0;
    for (int a = 0; a < s.dim; ++a) {
        if (s.size[a] <= 0 || v.stride[a] < 0) std::abort();
        last += (s.size[a] - 1) * v.stride[a];
    }
    if (s.dim > 0 && static_cast<uint64_t>(last + 1) * size > v.data.size()) {
        std::fprintf(stderr, "volume: strides reach %lld samples, data holds %zu bytes\n", static_cast<long long>(last + 1), v.data.size());
        std::abort();
    }
    uint64_t sum = 0;
    const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data.data());
    for (size_t i = 0; i < v.data.size(); ++i) sum += p[i];
    return sum;
}

}  // namespace isohull::fuzz
