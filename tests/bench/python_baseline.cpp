// The C++ baseline of tests/bench/python_vs.py: isohull-bench-python-baseline FILE.npy LEVEL
// REPEAT prints, as one JSON line, the seconds of each of REPEAT extractions of FILE on the CPU
// with one thread, through the Extractor that isohull.extract uses: scratch buffers kept
// between calls, the output mesh fresh each time (as a Python call returns new arrays).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <isohull/extractor.hpp>
#include <isohull/io/volume.hpp>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s FILE.npy LEVEL REPEAT\n", argv[0]);
        return 2;
    }
    try {
        const isohull::Volume volume = isohull::read_npy(argv[1]);
        isohull::ExtractorOptions options;
        options.backend = isohull::Backend::cpu;
        options.cpu.threads = 1;
        isohull::Extractor extractor(options);
        isohull::ExtractOptions extract;
        extract.isovalue = std::strtod(argv[2], nullptr);
        const int repeat = std::atoi(argv[3]);
        std::string seconds;
        size_t vertices = 0, simplices = 0;
        for (int r = 0; r < repeat; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            isohull::Mesh mesh = extractor.extract(volume.field(), extract);
            const auto t1 = std::chrono::steady_clock::now();
            vertices = mesh.num_vertices(), simplices = mesh.num_simplices();
            if (r) seconds += ",";
            seconds += std::to_string(std::chrono::duration<double>(t1 - t0).count());
        }
        std::printf("{\"vertices\":%zu,\"simplices\":%zu,\"seconds\":[%s]}\n", vertices, simplices, seconds.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isohull-bench-python-baseline: %s\n", e.what());
        return 1;
    }
    return 0;
}
