// The mesh writers against their floor: isohull-bench-writers [DIR (/tmp)] [REPEAT (5)]
// [THREADS (1,2)] writes the 256^3 gyroid's isosurface (8 periods, iso 0: 5,048,452
// triangles) as .ply, .off, .obj and .vtu into DIR and prints, per format and thread count, the
// best of REPEAT write_mesh times beside the best of REPEAT single write(2)s of the same bytes
// into a new file, each timed right after the previous one (the machine is noisy: read the
// ratios). The target is unlinked before each timed write: on this VM a write into pages freed
// seconds ago is several times slower than into pages just freed, and both sides should meet
// the same.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/io/mesh_writers.hpp>
#include <isohull/io/volume.hpp>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double one_write(const std::string& path, const std::vector<char>& bytes) {
    ::unlink(path.c_str());
    const auto t0 = Clock::now();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    size_t done = 0;
    while (fd >= 0 && done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) break;
        done += static_cast<size_t>(n);
    }
    if (fd >= 0) ::close(fd);
    return seconds(t0);
}

std::vector<char> contents(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : "/tmp";
    const int repeat = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    std::vector<int> thread_counts = {1, 2};
    if (argc > 3) thread_counts = {std::max(1, std::atoi(argv[3]))};
    const char* gyroid = "sin(8*_pi*x)*cos(8*_pi*y)+sin(8*_pi*y)*cos(8*_pi*z)+sin(8*_pi*z)*cos(8*_pi*x)";
    const isohull::Volume v = isohull::expression_volume(gyroid, {256, 256, 256}, {}, {.threads = 2});
    const isohull::Mesh mesh = isohull::extract_cpu(v.field(), {.isovalue = 0}, {.threads = 2});
    std::printf("gyroid: %zu vertices, %zu triangles; best of %d\n", mesh.num_vertices(), mesh.num_simplices(), repeat);
    for (const char* ext : {".ply", ".off", ".obj", ".vtu"})
        for (int threads : thread_counts) {
            const std::string path = dir + "/isohull-bench-writers" + ext, floor_path = dir + "/isohull-bench-floor" + ext;
            double writer = 1e9, floor = 1e9;
            size_t bytes = 0;
            for (int r = 0; r < repeat; ++r) {
                ::unlink(path.c_str());
                const auto t0 = Clock::now();
                isohull::write_mesh(path, mesh, {}, {.threads = threads});
                writer = std::min(writer, seconds(t0));
                const std::vector<char> data = contents(path);
                bytes = data.size();
                floor = std::min(floor, one_write(floor_path, data));
            }
            std::printf("%s %3.0f MB, %d thread%s: write_mesh %.3f s, one write %.3f s, ratio %.2f\n", ext, static_cast<double>(bytes) / 1e6, threads,
                        threads == 1 ? " " : "s", writer, floor, writer / floor);
            ::unlink(path.c_str());
            ::unlink(floor_path.c_str());
        }
}
