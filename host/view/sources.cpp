#include "sources.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/render/render.hpp>
#include <isohull/support/clock.hpp>

namespace isohull::view {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

Sources::Sources(const ScalarField& field, const ViewOptions& o, const Gpu& gpu) : field_(field), o_(o), gpu_(gpu) {
    const int d = field.shape.dim;
    if (!o.levels.empty() && d != 3) throw std::invalid_argument("view: interval volumes of 3D fields are drawn, not of a " + std::to_string(d) + "D one");
    if (d != 3 && d != 4) throw std::invalid_argument("view: a 3D field, or a 4D one with time its last axis, not a " + std::to_string(d) + "D one");
    const bool unscaled = o.scale == std::array<float, 3>{1, 1, 1};
    // Backend::automatic as the Extractor reads it: the GPU where it is one, not lavapipe.
    const bool gpu_wanted = o.extractor.backend == Backend::vulkan || (o.extractor.backend == Backend::automatic && !gpu.is_cpu);
    if (d == 3 && o.levels.empty() && gpu.can_embed && gpu_wanted && unscaled && !needs_world_finish(field.shape)) {
        embedded_ = std::make_unique<VulkanEmbeddedExtractor>(
            VulkanDeviceHandles{*gpu.vulkan.instance, *gpu.physical, *gpu.device, gpu.family, *gpu.queue});
        try {  // the first isovalue's classification: whether the grid fits one pass
            const VulkanMeshSizes sizes = embedded_->prepare(field_, {.isovalue = o.iso});
            fit(sizes.vertices, sizes.simplices, false);
            iso_ = o.iso, prepared_ = true;
            ++extractions_;
            return;
        } catch (const std::runtime_error&) {  // more than one pass of the device's memory: the host path
            embedded_.reset();
        }
    }
    host_.emplace(o.extractor);
    if (d == 4) grid4_ = slicing_grid(field.shape, {});
}

std::string Sources::description() const {
    if (embedded_) return "extracting on " + gpu_.name + " (embedded: into the buffers drawn)";
    return "extracting on " + (host_->backend() == Backend::cpu ? std::string("the CPU") : host_->device_name()) + ", drawing on " + gpu_.name;
}

uint64_t Sources::vertices() const { return o_.levels.empty() ? mesh_.vertices : volume_.num_vertices(); }
uint64_t Sources::simplices() const { return o_.levels.empty() ? mesh_.triangles : volume_.num_simplices(); }

void Sources::fit(uint64_t vertices, uint64_t triangles, bool host_visible) {
    const vk::BufferUsageFlags storage = vk::BufferUsageFlagBits::eStorageBuffer;
    auto make = [&](uint64_t bytes, vk::BufferUsageFlags usage, bool visible) {
        bytes += bytes / 2;  // room to grow: a drag of the isovalue remakes no buffer at each step
        return visible ? gpu_.host_buffer(bytes, usage) : gpu_.device_buffer(bytes, usage);
    };
    if (mesh_.positions.bytes < vertices * 12 || host_visible != host_visible_) {
        mesh_.positions = make(vertices * 12, storage | vk::BufferUsageFlagBits::eVertexBuffer, host_visible);
        mesh_.normals = make(vertices * 12, storage | vk::BufferUsageFlagBits::eVertexBuffer | vk::BufferUsageFlagBits::eTransferDst, false);
    }
    if (mesh_.indices.bytes < triangles * 12 || host_visible != host_visible_) mesh_.indices = make(triangles * 12, storage | vk::BufferUsageFlagBits::eIndexBuffer, host_visible);
    host_visible_ = host_visible;
    mesh_.vertices = vertices, mesh_.triangles = triangles;
}

void Sources::upload(const Mesh& mesh) {
    if (mesh.num_vertices() > UINT32_MAX || mesh.num_simplices() > UINT32_MAX) throw std::invalid_argument("view: more than 2^32 vertices or triangles");
    fit(mesh.num_vertices(), mesh.num_simplices(), true);
    mesh_.positions.write(mesh.positions.data(), mesh.positions.size() * sizeof(float));
    const std::vector<uint32_t> indices(mesh.simplices.begin(), mesh.simplices.end());
    mesh_.indices.write(indices.data(), indices.size() * sizeof(uint32_t));
}

void Sources::extract_4d(double iso) {
    ScalarField f = field_;
    f.shape = grid4_;
    host_->extract(f, {.isovalue = iso}, mesh4_);
    slicer_ = std::make_unique<TimeSlicer>(mesh4_, grid4_, layer_offsets(mesh4_, grid4_));
}

Sources::Change Sources::update(const Controls& c) {
    const auto started = Clock::now();
    Change change;
    if (!o_.levels.empty()) {
        if (levels_ == c.levels) return change;
        volume_ = interval_volume(*host_, field_, c.levels, {.threads = o_.extractor.cpu.threads});
        scale_positions(volume_.positions, o_.scale);
        levels_ = c.levels;
        change.uploaded = true;
    } else if (field_.shape.dim == 4) {
        const bool new_iso = iso_ != c.iso;
        if (!new_iso && t_ == c.t) return change;
        if (new_iso) extract_4d(c.iso);
        slicer_->slice(grid4_.origin[3] + index_time(field_.shape, c.t), slice_);
        scale_positions(slice_.positions, o_.scale);
        upload(slice_);
        iso_ = c.iso, t_ = c.t;
        change.uploaded = true;
    } else {
        if (iso_ == c.iso && !prepared_) return change;
        if (prepared_ && iso_ == c.iso) {
            prepared_ = false;
            change.generate = true;
            return change;
        }
        prepared_ = false;
        if (embedded_) {
            const VulkanMeshSizes sizes = embedded_->prepare({.isovalue = c.iso});  // the field stays on the device
            fit(sizes.vertices, sizes.simplices, false);
            change.generate = true;
        } else {
            Mesh mesh = host_->extract(field_, {.isovalue = c.iso});
            scale_positions(mesh.positions, o_.scale);
            upload(mesh);
            change.uploaded = true;
        }
        iso_ = c.iso;
    }
    extract_ms_ = 1000 * seconds_since(started);
    ++extractions_;
    return change;
}

void Sources::record_generation(const vk::raii::CommandBuffer& cmd) {
    // The last frame drew from these buffers: its reads before these writes.
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eVertexInput, vk::PipelineStageFlagBits::eComputeShader, {}, nullptr, nullptr, nullptr);
    embedded_->record(*cmd, *mesh_.positions.buffer, 0, *mesh_.indices.buffer, 0);
}

}  // namespace isohull::view
