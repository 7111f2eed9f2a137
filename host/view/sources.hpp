// Where the viewer's geometry comes from, remade when the controls change it:
//  - a 3D surface on a grid the embedding API takes, on a GPU (or lavapipe with --backend
//    vulkan): VulkanEmbeddedExtractor on the viewer's device, classifying between frames and generating inside the frame's command buffer,
//    straight into the buffers drawn (no copy through the host);
//  - a 4D field: extracted once an isovalue (the Extractor's backend), sliced at t by a
//    TimeSlicer for each time shown, the slice uploaded;
//  - an interval volume (levels): interval_volume, drawn as a volume;
//  - any other 3D surface (axis coordinates, a --scale, a grid too large for one pass,
//    --backend cpu, lavapipe): the Extractor's mesh, uploaded.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/extractor.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/vulkan/embed.hpp>

#include "controls.hpp"
#include "gpu.hpp"
#include "viewer.hpp"

namespace isohull::view {

// The surface's buffers on the viewer's device, grown as meshes need.
struct MeshOnGpu {
    render::Buffer positions, indices, normals;  // 3 floats, 3 uint32, 3 int32 (scene's VertexNormals)
    uint64_t vertices = 0, triangles = 0;
};

class Sources {
public:
    Sources(const ScalarField& field, const ViewOptions& options, const Gpu& gpu);

    struct Change {
        bool generate = false;  // the frame must record_generation (then the normals)
        bool uploaded = false;  // new triangles (the normals to sum) or a new volume
    };
    // Brings the geometry to the controls' isovalue, time or levels.
    Change update(const Controls& c);
    void record_generation(const vk::raii::CommandBuffer& cmd);

    const MeshOnGpu& mesh() const { return mesh_; }
    const SolidMesh& volume() const { return volume_; }
    std::string description() const;    // what extracts, on which device
    uint64_t vertices() const, simplices() const;
    double extract_ms() const { return extract_ms_; }  // the last extraction or slice, host side
    uint64_t extractions() const { return extractions_; }

private:
    void extract_4d(double iso);
    void upload(const Mesh& mesh);
    void fit(uint64_t vertices, uint64_t triangles, bool host_visible);

    const ScalarField field_;
    const ViewOptions& o_;
    const Gpu& gpu_;
    std::unique_ptr<VulkanEmbeddedExtractor> embedded_;
    std::optional<Extractor> host_;
    MeshOnGpu mesh_;
    bool host_visible_ = false;
    SolidMesh volume_;
    // 4D: the slicing grid's mesh at iso_, sliced by slicer_.
    GridShape grid4_;
    Mesh mesh4_, slice_;
    std::unique_ptr<TimeSlicer> slicer_;
    std::optional<double> iso_, t_;
    bool prepared_ = false;  // classified by the constructor, not generated yet
    std::vector<double> levels_;
    double extract_ms_ = 0;
    uint64_t extractions_ = 0;
};

}  // namespace isohull::view
