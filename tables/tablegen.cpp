// Build-time generator of the built-in cube tables: isohull-tablegen DIM OUT [--pure-hull].
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <thread>

#include <isohull/tables/table.hpp>

int main(int argc, char** argv) {
    using namespace isohull::tables;
    if (argc < 3 || argc > 4 || (argc == 4 && std::strcmp(argv[3], "--pure-hull") != 0)) {
        std::fprintf(stderr, "usage: isohull-tablegen DIM OUT [--pure-hull]\n");
        return 2;
    }
    try {
        PatchGenerator gen(make_cube(std::stoi(argv[1])), PatchOptions{argc == 4});
        build_table(gen, static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))).save(argv[2]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isohull-tablegen: %s\n", e.what());
        return 1;
    }
    return 0;
}
