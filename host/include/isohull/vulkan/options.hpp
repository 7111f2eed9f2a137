// Settings and timings of the Vulkan backend: plain data, with no Vulkan header, so that code
// choosing a backend at run time (isohull/extractor.hpp) compiles whether or not the backend
// was built. None of the settings changes the output.
#pragma once

#include <cstdint>
#include <string>

namespace isohull {

struct VulkanOptions {
    std::string device;       // name substring or index (see `isohull extract --help`)
    bool validation = false;  // also with ISOHULL_VULKAN_VALIDATION=1 in the environment
    // Largest grid-sized buffer (field, per-vertex and per-cell arrays) to use, in bytes (0: the
    // device's maxStorageBufferRange). Grids beyond it are processed in slabs; the tests lower
    // it to cross slab boundaries.
    uint64_t max_binding_bytes = 0;
    // Copy the field into device memory and the outputs out of it even where host and device
    // share memory (they are copied anyway where they do not); for tests of that path.
    bool staging = false;
    // A submission not finished after this long is taken as a hung device: an error, not a
    // wait without end (0: wait as long as it takes). A slab of the largest binding on
    // lavapipe takes seconds.
    double timeout_seconds = 300;
    // With no device named: of the devices of the best type, the (rank_on_node mod their
    // number)-th, so that the ranks of an MPI job on one node take a GPU each.
    int rank_on_node = 0;
};

// GPU times of the passes, in milliseconds (device timestamps).
struct VulkanPassTimes {
    double classify = 0, scan = 0, compact = 0, generate = 0;  // summed over slabs
    // The field's upload: its copy into the device's buffer by the host (host clock) and, where
    // it is staged, from there to device memory (device timestamps). Not in the four above.
    double upload = 0;
    int slabs = 0;
    int uploads = 0;  // of a slab's field to the device: one a slab, which a batch's isovalues share
    int uploads_ahead = 0;  // of those, made ahead of the extraction (VulkanExtractor::prefetch)
    // Submissions the host waited for: up to 4D, a slab's batch of n isovalues takes n + 1 (5D
    // and 6D: 3 n, the host looking up each isovalue's cases between two).
    int submissions = 0;
};

}  // namespace isohull
