// isohull::mpi through the installed package, run under mpirun: each rank holds only the layers
// its slab reads of a sphere's field, the ranks extract it and write one PLY together, and rank
// 0 checks that the file is the single process's, byte for byte, and that the mesh gathered to
// it is the single process's mesh.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <mpi.h>

#include <isohull/cpu/extract.hpp>
#include <isohull/io/mesh_writers.hpp>
#include <isohull/mpi/extract_mpi.hpp>

namespace {

float sphere(int64_t x, int64_t y, int64_t z) { return static_cast<float>(std::sqrt((x - 19.5) * (x - 19.5) + (y - 17.5) * (y - 17.5) + (z - 15.5) * (z - 15.5))); }

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

int main(int argc, char** argv) {
    isohull::mpi::Job job(argc, argv);
    isohull::GridShape shape;
    shape.dim = 3;
    shape.size = {40, 36, 32};
    const std::string out = argc > 1 ? argv[1] : "sphere";
    int ok = 1;
    try {
        // The layers this rank's slab reads, alone (as a reader asked for them would give).
        const isohull::SlabReach reach = isohull::mpi::reach_of_rank(shape, {}, job.rank(), job.size());
        std::vector<float> held;
        for (int64_t z = reach.first; z <= reach.last; ++z)
            for (int64_t y = 0; y < shape.size[1]; ++y)
                for (int64_t x = 0; x < shape.size[0]; ++x) held.push_back(sphere(x, y, z));
        isohull::GridShape held_shape = shape;
        held_shape.size[2] = reach.last - reach.first + 1;
        const isohull::HeldLayers layers{isohull::ScalarField::dense(held_shape, isohull::ScalarType::f32, held.data()), reach.first};

        isohull::mpi::RankMesh part;
        isohull::mpi::extract(job.comm(), shape, {}, layers, {.isovalue = 12.25}, {.threads = 1}, part);
        isohull::mpi::write_files(job.comm(), isohull::mesh_files(out + ".ply", part.mesh, part.part));
        isohull::Mesh gathered;
        isohull::mpi::gather(job.comm(), part, gathered);

        if (job.rank() == 0) {
            std::vector<float> all;
            for (int64_t z = 0; z < shape.size[2]; ++z)
                for (int64_t y = 0; y < shape.size[1]; ++y)
                    for (int64_t x = 0; x < shape.size[0]; ++x) all.push_back(sphere(x, y, z));
            const isohull::Mesh one = isohull::extract_cpu(isohull::ScalarField::dense(shape, isohull::ScalarType::f32, all.data()), {.isovalue = 12.25});
            isohull::write_mesh(out + ".one.ply", one);
            const bool same_file = bytes_of(out + ".ply") == bytes_of(out + ".one.ply");
            const bool same_mesh = gathered.simplices == one.simplices && gathered.positions == one.positions;
            std::printf("%s: %d ranks wrote the single process's PLY (%zu triangles)\n", same_file ? "ok" : "FAILED", job.size(), one.num_simplices());
            std::printf("%s: the mesh gathered to rank 0 is the single process's\n", same_mesh ? "ok" : "FAILED");
            ok = same_file && same_mesh && one.num_simplices() == 5612;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer_mpi: %s\n", e.what());
        ok = 0;
    }
    int all_ok = 0;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, job.comm());
    return all_ok ? 0 : 1;
}
