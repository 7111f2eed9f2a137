// The extraction passes over one slab on one Context, for both public APIs: VulkanExtractor
// (slab by slab, into a Mesh) and VulkanEmbeddedExtractor (one slab, generation recorded into
// a caller's command buffer). Internal to host/vulkan.
#pragma once

#include <array>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <thread>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/vulkan/options.hpp>

#include "buffers.hpp"
#include "context.hpp"
#include "kernels.hpp"
#include "passes.hpp"
#include "slabs.hpp"
#include "table_upload.hpp"

namespace isohull::gpu {

// What classification found in a slab: the sizes of its outputs and of the generation passes.
struct SlabTotals {
    int dim = 0;
    ScalarType type = ScalarType::f32;
    uint64_t cells = 0;  // grid cells held
    uint64_t words = 0;  // sign words (shaders/sign_words.glsl)
    int64_t row_length = 0;
    std::optional<uint64_t> busy_rows;  // trimmed: the busy rows listed in the pool's busy_rows
    uint64_t vertices = 0, simplices = 0, active = 0;  // the slab's own mesh vertices, its simplices and active cells
    uint64_t counted = 0;  // its vertices and those of layer owned_end, which its top cells name (the next slab's first ones)
    uint32_t uniforms = 0;  // the pool's uniform block (index) of its classification, which its generation binds
};

// Where generation writes: the pool's buffers, or a caller's.
struct Outputs {
    BufferRef positions, edge_of_vertex, simplices;
};

class Engine {
public:
    // On a Context made from ContextOptions, or on a caller's device (Context::Borrowed).
    template <class ContextArgument>
    explicit Engine(const ContextArgument& c, uint64_t max_binding_bytes = 0, bool staging = false)
        : context_(c), kernels_(context_), buffers_(context_), tables_(buffers_), max_binding_bytes_(max_binding_bytes),
          staged_(staging || !context_.unified_memory()) {}
    ~Engine();

    const Context& context() const { return context_; }
    BufferPool& buffers() { return buffers_; }

    // The grid's checks (check_grid_shape; 32-bit vertex indices over the whole grid unless
    // `whole_mesh` is false: a part of a larger mesh whose ids count from its first vertex) and
    // its slabs.
    SlabPlan plan(const ScalarField& field, bool whole_mesh = true) const;
    // Halves the largest binding the slabs are planned for, after an allocation failed; false
    // once a slab would be too thin for plan() (four layers).
    bool shrink_slabs(const ScalarField& field);
    uint64_t slab_binding_bytes() const { return binding_limit(); }
    // classify_vertices to scan_simplices for one slab, in one submission, waited for. field.data
    // holds the layers from data_first_layer on (copy_slab_values). With field_resident the
    // slab's values are those the last call uploaded (another isovalue of the same slab): they
    // are not copied again. With generate_first (then field_resident, up to 4D), the totals the
    // last call returned: that isovalue's generation into the pool's host buffers goes first in
    // the same submission, reading the scratch buffers before this classification rewrites
    // them (a batch of n isovalues in n + 1 submissions a slab).
    SlabTotals classify(const ScalarField& field, const ExtractOptions& options, const SlabPlan& plan, const Slab& slab, uint64_t vertex_base,
                        VulkanPassTimes& times, int64_t data_first_layer = 0, bool field_resident = false,
                        const SlabTotals* generate_first = nullptr);
    // compact_cells, place_vertices, write_simplices into `rec`, for the slab classify() last
    // returned `totals` of: they read the buffers it left in the pool.
    void record_generation(Recorder& rec, const SlabTotals& totals, const Outputs& out);
    // The same into the pool's host buffers positions, edge_of_vertex and simplices.
    void record_generation_for_host(Recorder& rec, const SlabTotals& totals);
    // Throws std::runtime_error with the validation layer's messages, if it left any.
    void throw_validation_messages();

    // The upload of a field ahead of its extraction, so that it overlaps the passes over the
    // fields before it: on a thread of its own, `next`'s values go to one of two field buffers
    // that no extraction is reading and, staged, from there to device memory on the upload
    // queue, signalling the upload timeline (Context::upload_timeline), which the first
    // submission of its extraction waits for. Two can be pending (the field being extracted
    // next, and the one after it); a third, or an extraction of a field not pending when two
    // are, waits for the older and takes its buffer. Only a field of one slab, on a device with
    // timeline semaphores; false (and nothing started) otherwise. next.data must stay as it is
    // until the prefetch is taken or dropped.
    bool prefetch(const ScalarField& next);
    // At the start of an extraction of `field`, one slab: true when it is a field prefetched
    // (the same data, type, strides and sizes); its values are then those the passes read, and
    // the time of its host copy is added to `times`. False otherwise; the prefetches of other
    // fields stay pending.
    bool take_prefetch(const ScalarField& field, VulkanPassTimes& times);
    // Both pending prefetches, their threads joined and their copies run, forgotten.
    void drop_prefetches();

private:
    // A prefetch: its field, the buffer slot it fills, the thread filling it and the copy to
    // device memory it submitted (kept until that copy has run).
    struct Ahead {
        ScalarField field;
        uint32_t slot = 0;
        uint64_t value = 0;  // the upload timeline's value its copy signals; 0 unstaged
        uint64_t order = 0;  // prefetches count from 1: the older of two is dropped first
        double host_ms = 0;
        bool submitted = false;  // the copy (a faked hang submits nothing)
        std::exception_ptr failure;
        vk::raii::CommandPool pool{nullptr};
        vk::raii::CommandBuffers commands{nullptr};
        std::thread thread;
    };
    uint64_t binding_limit() const;
    bool copy_done(const Ahead& a) const;
    void forget(std::unique_ptr<Ahead>& a);
    void drop_prefetch(uint32_t slot);
    void release_taken();
    uint32_t free_field_slot(uint32_t preferred);
    const Buffer& field_for_passes();
    const Buffer& upload_slab(const ScalarField& field, const ExtractOptions& options, const SlabPlan& plan, const Slab& slab,
                              uint64_t vertex_base, int64_t data_first_layer, bool field_resident, VulkanPassTimes& times);
    std::vector<double> submit_slab(Recorder& rec, bool& copying, VulkanPassTimes& times);
    bool classify_vertices(const PassTarget& t, ScalarType type, const Slab& slab);
    void count_edges_and_simplices(const PassTarget& t, const Slab& slab, bool trimmed, bool lazy);
    void lookup_cells(std::optional<Recorder>& rec, const Buffer& grid, const Slab& slab, const ExtractOptions& options, bool& copying,
                      VulkanPassTimes& times);
    const Buffer& scan(const PassTarget& t, const SlabPlan& plan, const Slab& slab, bool trimmed);
    SlabTotals read_totals(const Buffer& totals, const ScalarField& field, const SlabPlan& plan, const Slab& slab, uint64_t vertex_base) const;

    Context context_;
    Kernels kernels_;
    BufferPool buffers_;
    TableUploader tables_;
    uint64_t max_binding_bytes_;  // VulkanOptions::max_binding_bytes
    // Staged: the field is copied into device memory before the passes and the outputs out of
    // it after them (without unified memory, or when asked for: VulkanOptions::staging).
    bool staged_;
    // Which of the two field buffers (BufferPool index) the passes read; a prefetch writes the
    // other. The value of the upload timeline the next submission waits for (0: none).
    uint32_t field_slot_ = 0;
    uint32_t uniforms_slot_ = 0;  // the uniform block upload_slab wrote last (of two)
    uint64_t wait_upload_ = 0, prefetches_ = 0;
    uint64_t upload_value_ = 0;  // the timeline's last value, under Context::lock_queues
    std::array<std::unique_ptr<Ahead>, 2> ahead_;  // pending, by slot
    std::unique_ptr<Ahead> taken_;  // taken: its copy kept until the passes have waited for it
};

}  // namespace isohull::gpu
