#include "engine.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <isohull/support/clock.hpp>

namespace isohull::gpu {

namespace {

double total(const std::vector<double>& ms) { return std::accumulate(ms.begin(), ms.end(), 0.0); }

}  // namespace

uint64_t Engine::binding_limit() const {
    const uint64_t device = context_.properties().limits.maxStorageBufferRange;
    return max_binding_bytes_ ? std::min(device, max_binding_bytes_) : device;
}

SlabPlan Engine::plan(const ScalarField& f, bool whole_mesh) const {
    check_grid_shape(f.shape);
    if (whole_mesh && static_cast<uint64_t>(f.shape.num_vertices()) > std::numeric_limits<uint32_t>::max())
        throw std::runtime_error("grid too large for 32-bit vertex indices on the Vulkan backend");
    return SlabPlan::of(f.shape, scalar_type_size(f.type), binding_limit(), context_.device_name());
}

bool Engine::shrink_slabs(const ScalarField& f) {
    const uint64_t half = binding_limit() / 2;
    if (half < 4096) return false;
    const uint64_t before = max_binding_bytes_;
    max_binding_bytes_ = half;
    try {
        plan(f);
    } catch (const std::runtime_error&) {  // a layer no longer fits
        max_binding_bytes_ = before;
        return false;
    }
    return true;
}

void Engine::throw_validation_messages() {
    if (auto messages = context_.take_validation_messages(); !messages.empty())
        throw std::runtime_error("Vulkan validation: " + messages.front() +
                                 (messages.size() > 1 ? " (and " + std::to_string(messages.size() - 1) + " more)" : ""));
}

const Buffer& Engine::field_for_passes() { return buffers_.at(staged_ ? BufferName::field_device : BufferName::field, field_slot_); }

Engine::~Engine() {
    // Every thread first: a joinable std::thread must not be destroyed.
    for (auto& a : ahead_)
        if (a && a->thread.joinable()) a->thread.join();
    for (uint32_t slot = 0; slot < 2; ++slot) {
        try {
            drop_prefetch(slot);
        } catch (...) {  // a lost device: nothing is left to wait for
        }
    }
    release_taken();
}

namespace {

bool same_values(const ScalarField& a, const ScalarField& b) {
    if (a.data != b.data || a.type != b.type || a.stride != b.stride || a.shape.dim != b.shape.dim) return false;
    for (int k = 0; k < a.shape.dim; ++k)
        if (a.shape.size[k] != b.shape.size[k]) return false;
    return true;
}

}  // namespace

// Whether a prefetch's copy to device memory, if it submitted one, has run: false when the
// device did not finish it in time (or was lost).
bool Engine::copy_done(const Ahead& a) const {
    if (!a.submitted) return true;
    try {
        return context_.device().waitSemaphores(vk::SemaphoreWaitInfo({}, *context_.upload_timeline(), a.value), context_.timeout_ns()) ==
               vk::Result::eSuccess;
    } catch (const vk::SystemError&) {
        return false;
    }
}

// Forgets a prefetch, its thread joined, once its copy has run. One the device never finished is
// left as it is (its command pool may still be in use), not freed.
void Engine::forget(std::unique_ptr<Ahead>& a) {
    if (!a) return;
    if (a->thread.joinable()) a->thread.join();
    if (!copy_done(*a)) (void)a.release();
    a.reset();
}

void Engine::drop_prefetch(uint32_t slot) { forget(ahead_[slot]); }

void Engine::drop_prefetches() {
    for (uint32_t slot = 0; slot < 2; ++slot) drop_prefetch(slot);
}

// The prefetch last taken: its copy has run once the submission that waited for it has, or is
// waited for here, before its buffer is written again (a retry in smaller slabs).
void Engine::release_taken() {
    forget(taken_);
    wait_upload_ = 0;
}

// A field buffer no prefetch is filling or has filled: one that is free, else the older
// prefetch's, dropped.
uint32_t Engine::free_field_slot(uint32_t preferred) {
    if (!ahead_[preferred]) return preferred;
    const uint32_t other = preferred ^ 1u;
    if (ahead_[other] && ahead_[other]->order > ahead_[preferred]->order) {
        drop_prefetch(preferred);
        return preferred;
    }
    drop_prefetch(other);
    return other;
}

bool Engine::prefetch(const ScalarField& next) {
    if (!*context_.upload_timeline()) return false;
    SlabPlan p;
    try {
        p = plan(next);
    } catch (const std::runtime_error&) {  // the extraction says why
        return false;
    }
    if (p.slabs != 1) return false;
    for (const auto& pending : ahead_)
        if (pending && same_values(pending->field, next)) return true;
    release_taken();  // its buffer may be the one this prefetch fills
    auto a = std::make_unique<Ahead>();
    a->field = next;
    a->slot = free_field_slot(field_slot_ ^ 1u);
    a->order = ++prefetches_;
    const Slab slab = p.slab(next.shape, 0);
    const uint64_t bytes = slab.grid_vertices() * scalar_type_size(next.type);
    // The buffers are made here: the pool is this thread's alone. Without them (out of memory),
    // the field is uploaded as its extraction reaches it.
    Buffer* host = nullptr;
    const Buffer* device = nullptr;
    try {
        host = &buffers_.get(BufferName::field, bytes, a->slot);
        if (staged_) device = &buffers_.get(BufferName::field_device, bytes, a->slot);
        if (device) {
            a->pool = vk::raii::CommandPool(context_.device(), vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eTransient, context_.upload_family()));
            a->commands = vk::raii::CommandBuffers(context_.device(), vk::CommandBufferAllocateInfo(*a->pool, vk::CommandBufferLevel::ePrimary, 1));
        }
    } catch (const std::runtime_error&) {
        return false;
    }
    Ahead* ahead = a.get();
    a->thread = std::thread([this, ahead, p, slab, host, device, bytes] {
        try {
            const auto started = std::chrono::steady_clock::now();
            copy_slab_values(ahead->field, p, slab, host->data());
            ahead->host_ms = 1e3 * seconds_since(started);
            if (!device) return;
            const vk::raii::CommandBuffer& cmd = ahead->commands[0];
            cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
            cmd.copyBuffer(host->handle(), device->handle(), vk::BufferCopy(0, 0, bytes));
            cmd.end();
            // The semaphore's signal makes the copy's writes available to the passes that wait.
            const vk::Semaphore timeline = *context_.upload_timeline();
            const vk::CommandBuffer handle = *cmd;
            if (context_.faults().device_lost) throw vk::DeviceLostError("injected");
            if (context_.faults().hang) return;
            // Two prefetches' threads may race here: the values go up in submission order, as a
            // timeline's signals must, and a wait for one is a wait for every copy before it
            // (a signal's first scope holds every command submitted before it on its queue).
            const auto lock = context_.lock_queues();
            ahead->value = ++upload_value_;
            vk::TimelineSemaphoreSubmitInfo values;
            values.setSignalSemaphoreValues(ahead->value);
            const vk::SubmitInfo info(vk::SubmitInfo({}, {}, handle, timeline).setPNext(&values));
            context_.upload_queue().submit(info);
            ahead->submitted = true;
        } catch (const vk::DeviceLostError&) {
            ahead->failure = std::make_exception_ptr(
                std::runtime_error("Vulkan device " + context_.device_name() + " was lost (VK_ERROR_DEVICE_LOST); --backend cpu gives the same output"));
        } catch (...) {
            ahead->failure = std::current_exception();
        }
    });
    ahead_[a->slot] = std::move(a);
    return true;
}

bool Engine::take_prefetch(const ScalarField& field, VulkanPassTimes& times) {
    for (std::unique_ptr<Ahead>& pending : ahead_) {
        if (!pending || !same_values(pending->field, field)) continue;
        pending->thread.join();
        std::unique_ptr<Ahead> a = std::move(pending);
        if (a->failure) std::rethrow_exception(a->failure);
        release_taken();
        field_slot_ = a->slot;
        wait_upload_ = a->submitted ? a->value : 0;
        times.upload += a->host_ms;
        ++times.uploads, ++times.uploads_ahead;
        taken_ = std::move(a);
        return true;
    }
    return false;
}

// What the host writes for a slab: the uniform block, the field (unless it is resident), the tables.
const Buffer& Engine::upload_slab(const ScalarField& f, const ExtractOptions& o, const SlabPlan& plan, const Slab& slab, uint64_t vertex_base,
                                  int64_t data_first_layer, bool field_resident, VulkanPassTimes& times) {
    const int d = f.shape.dim;
    const GridParams p = grid_params(f.shape, plan, slab, o.isovalue, vertex_base);
    // The other block than the last: a generation recorded with this classification reads that one.
    uniforms_slot_ ^= 1u;
    Buffer& grid = buffers_.get(BufferName::uniforms, sizeof p, uniforms_slot_);
    std::memcpy(grid.data(), &p, sizeof p);
    if (!field_resident) {
        release_taken();
        field_slot_ = free_field_slot(field_slot_);  // not one a prefetch holds
        const auto started = std::chrono::steady_clock::now();
        copy_slab_values(f, plan, slab, buffers_.get(BufferName::field, slab.grid_vertices() * scalar_type_size(f.type), field_slot_).data(),
                         data_first_layer);
        times.upload += 1e3 * seconds_since(started);
    }
    if (d <= CellTable::kMaxFullDim) tables_.upload_full(d, o.pure_hull);
    tables_.upload_cube_edges(d, o.pure_hull, p);
    return grid;
}

SlabTotals Engine::classify(const ScalarField& f, const ExtractOptions& o, const SlabPlan& plan, const Slab& slab, uint64_t vertex_base,
                            VulkanPassTimes& times, int64_t data_first_layer, bool field_resident, const SlabTotals* generate_first) {
    const bool lazy = f.shape.dim > CellTable::kMaxFullDim;
    const Buffer& grid = upload_slab(f, o, plan, slab, vertex_base, data_first_layer, field_resident, times);
    // One submission from the copy to device memory to the scans (5D and 6D: two, around the
    // host's lookup of the cases found); the host reads only the totals, after it.
    std::optional<Recorder> rec(std::in_place, context_, 80, 12);
    uint64_t replaced = 0;
    if (generate_first) {
        if (!field_resident || lazy) throw std::logic_error("vulkan: a generation recorded before a classification that is not of its slab, or lazy");
        record_generation_for_host(*rec, *generate_first);
        replaced = buffers_.replaced();
    }
    if (!field_resident) ++times.uploads;
    bool copying = staged_ && !field_resident;
    if (copying) {
        const uint64_t bytes = slab.grid_vertices() * scalar_type_size(f.type);
        rec->timestamp();
        rec->copy(buffers_.at(BufferName::field, field_slot_), 0, buffers_.get(BufferName::field_device, bytes, field_slot_), 0, bytes);
    }
    const uint32_t first = rec->mark();
    const PassTarget t{*rec, kernels_, grid, buffers_};
    const bool trimmed = classify_vertices(t, f.type, slab);
    count_edges_and_simplices(t, slab, trimmed, lazy);
    if (lazy) lookup_cells(rec, grid, slab, o, copying, times);
    rec->timestamp();
    const Buffer& totals = scan({*rec, kernels_, grid, buffers_}, plan, slab, trimmed);
    rec->timestamp();
    // The classification of the same slab asks for the sizes the last one did, so the buffers the
    // generation recorded above reads are the ones it recorded.
    if (generate_first && buffers_.replaced() != replaced)
        throw std::logic_error("vulkan: a buffer that a recorded generation reads was replaced before its submission");
    std::vector<double> ms = submit_slab(*rec, copying, times);  // [generation,] ..., the scans
    if (generate_first) {
        times.compact += ms[0], times.generate += ms[1];  // (its copy to the host, staged, is not timed)
        ms.erase(ms.begin(), ms.begin() + first);
    }
    times.classify += total(ms) - ms.back();
    times.scan += ms.back();
    SlabTotals s = read_totals(totals, f, plan, slab, vertex_base);
    s.uniforms = uniforms_slot_;
    if (trimmed) s.busy_rows = totals.as<uint64_t>()[5];
    return s;
}

// Submits the slab's commands and waits. The first submission waits for a prefetched field's
// copy to device memory and, with `copying`, begins with the slab's own copy, whose interval
// goes to the upload time (and `copying` is cleared): the other intervals are returned.
std::vector<double> Engine::submit_slab(Recorder& rec, bool& copying, VulkanPassTimes& times) {
    std::vector<double> ms = rec.submit(wait_upload_);
    release_taken();  // a prefetch's copy: it has run
    if (copying && !ms.empty()) times.upload += ms.front(), ms.erase(ms.begin());
    copying = false;
    return ms;
}

// classify_vertices and, where rows are short enough, busy_rows (their list and number stay on
// the device for the count pass). Returns whether the rows were trimmed.
bool Engine::classify_vertices(const PassTarget& t, ScalarType type, const Slab& slab) {
    const uint64_t rows = slab.rows();
    const bool trim = slab.shape.size[0] <= BusyRows::kMaxRowLength;
    const uint64_t words = ClassifyVertices::words_of(slab.shape);
    const Buffer& signs = buffers_.get(BufferName::signs, words * ClassifyVertices::kWordBytes);
    ClassifyVertices{.type = type, .field = field_for_passes(), .signs = signs, .flags = buffers_.get(BufferName::flags, 16), .words = words}
        .record(t);
    if (trim)
        BusyRows{.signs = signs, .rows = rows, .list = buffers_.get(BufferName::busy_rows, rows * 4), .count = buffers_.get(BufferName::busy_count, 16)}
            .record(t);
    return trim;
}

void Engine::count_edges_and_simplices(const PassTarget& t, const Slab& slab, bool trimmed, bool lazy) {
    const uint64_t words = ClassifyVertices::words_of(slab.shape), cells = slab.cells(), vertices = slab.grid_vertices();
    CountEdgesAndSimplices{
        .shape = slab.shape,
        .signs = buffers_.at(BufferName::signs),
        .flags = buffers_.at(BufferName::flags),
        .edge_masks = buffers_.get(BufferName::edge_masks, (vertices + 3) / 4 * 4),  // whole uints: the host reads one (scan())
        .edge_before = buffers_.get(BufferName::edge_before, vertices),
        .word_vertices = buffers_.get(BufferName::word_vertices, words * 4),
        .cell_codes = buffers_.get(BufferName::cell_codes, cells * 4),
        .word_simplices = buffers_.get(BufferName::word_simplices, words * 4),
        .word_active = buffers_.get(BufferName::word_active, words * 4),
        .table_offsets = lazy ? nullptr : &buffers_.at(BufferName::table_offsets),
        .cell_codes64 = lazy ? &buffers_.get(BufferName::cell_codes64, cells * 8) : nullptr,
        .busy_rows = trimmed ? &buffers_.at(BufferName::busy_rows) : nullptr,
        .busy_count = trimmed ? &buffers_.at(BufferName::busy_count) : nullptr,
        .rows = slab.rows(),
    }.record(t);
}

// 5D and 6D: the cases `rec` computed are read back (it is submitted), their lazy entries
// uploaded as a compact table, and lookup_cells recorded into a new `rec`.
void Engine::lookup_cells(std::optional<Recorder>& rec, const Buffer& grid, const Slab& slab, const ExtractOptions& o, bool& copying,
                          VulkanPassTimes& times) {
    const uint64_t cells = slab.cells();
    const Buffer& codes64 = buffers_.at(BufferName::cell_codes64);
    const Buffer& host_codes = buffers_.get(BufferName::cell_codes64_host, cells * 8);
    rec->copy(codes64, 0, host_codes, 0, cells * 8);
    rec->timestamp();
    times.classify += total(submit_slab(*rec, copying, times));
    const uint64_t cases = tables_.upload_compact(slab.shape.dim, o.pure_hull, {host_codes.as<uint64_t>(), cells});
    rec.emplace(context_, 64, 8);
    rec->timestamp();
    LookupCells{.cell_codes64 = codes64,
                .table_cases = buffers_.at(BufferName::table_cases),
                .table_offsets = buffers_.at(BufferName::table_offsets),
                .cell_codes = buffers_.at(BufferName::cell_codes),
                .word_simplices = buffers_.at(BufferName::word_simplices),
                .word_active = buffers_.at(BufferName::word_active),
                .words = ClassifyVertices::words_of(slab.shape),
                .cases = cases}
        .record({*rec, kernels_, grid, buffers_});
}

// scan_vertices, scan_simplices and the active cells' scan, over the sign words, and the copies
// of what the host needs into `totals`: the three totals, where the slab's own vertices end
// (layer owned_end is numbered, for the ids the top cells use, but owned by the next slab) and,
// trimmed, the number of busy rows.
const Buffer& Engine::scan(const PassTarget& t, const SlabPlan& plan, const Slab& slab, bool trimmed) {
    const uint64_t words = ClassifyVertices::words_of(slab.shape), owned_end = plan.owned_vertices_end(slab);
    const uint64_t total_at = (words + 1023) / 1024 * 8;
    const Buffer& word_vertices = buffers_.at(BufferName::word_vertices);
    const Buffer& vertex_sums = scan_vertices(word_vertices, words).record(t);
    const Buffer& simplex_sums = scan_simplices(buffers_.at(BufferName::word_simplices), words).record(t);
    const Buffer& active_sums = scan_active(buffers_.at(BufferName::word_active), words).record(t);
    const Buffer& totals = buffers_.get(BufferName::totals, 48);
    // The busy rows' number stays in device memory, which every invocation of the count pass
    // reads; the host reads this copy.
    if (trimmed) t.recorder.copy(buffers_.at(BufferName::busy_count), 0, totals, 40, 8);
    t.recorder.copy(vertex_sums, total_at, totals, 0, 8);
    t.recorder.copy(simplex_sums, total_at, totals, 8, 8);
    t.recorder.copy(active_sums, total_at, totals, 16, 8);
    if (owned_end < slab.grid_vertices()) {
        const uint64_t n0 = static_cast<uint64_t>(slab.shape.size[0]);
        if (slab.shape.dim == 1) {
            // Layer owned_end is one vertex, the last numbered: its mask (in the uint that holds its
            // byte) says how many it has.
            t.recorder.copy(buffers_.at(BufferName::edge_masks), owned_end / 4 * 4, totals, 24, 4);
        } else {
            // Layer owned_end begins a row, so a word: its first id.
            const uint64_t word = owned_end / n0 * ClassifyVertices::words_per_row(slab.shape.size[0]);
            t.recorder.copy(word_vertices, word * 4, totals, 24, 4);
            t.recorder.copy(vertex_sums, word / 1024 * 8, totals, 32, 8);
        }
    }
    return totals;
}

SlabTotals Engine::read_totals(const Buffer& totals, const ScalarField& f, const SlabPlan& plan, const Slab& slab, uint64_t vertex_base) const {
    const uint64_t* t = totals.as<uint64_t>();
    const bool shared_top = plan.owned_vertices_end(slab) < slab.grid_vertices();
    SlabTotals s{.dim = f.shape.dim, .type = f.type, .cells = slab.cells(), .words = ClassifyVertices::words_of(slab.shape), .row_length = slab.shape.size[0]};
    // Without cells (an axis of one vertex; then every slab has none) no edge is a mesh vertex.
    const uint64_t top = t[3] & 0xffffffffu;  // a 32-bit value: see scan()
    // 1D: the last vertex's mask, but a row that is not busy (then nothing is counted) has its
    // masks left from an earlier slab or isovalue (CountEdgesAndSimplices zero-fills counts only).
    const uint64_t top_marks = t[0] == 0 ? 0 : static_cast<uint64_t>(std::popcount((top >> (plan.owned_vertices_end(slab) % 4 * 8)) & 0xffu));
    const uint64_t owned = f.shape.dim == 1 ? t[0] - top_marks : top + t[4];
    s.vertices = slab.cells() == 0 ? 0 : shared_top ? owned : t[0];
    s.counted = slab.cells() == 0 ? 0 : t[0];
    s.simplices = t[1];
    s.active = t[2];
    if (vertex_base + s.counted > std::numeric_limits<uint32_t>::max())
        throw std::runtime_error("mesh too large for 32-bit indices on the Vulkan backend");
    return s;
}

void Engine::record_generation(Recorder& rec, const SlabTotals& s, const Outputs& out) {
    const PassTarget t{rec, kernels_, buffers_.at(BufferName::uniforms, s.uniforms), buffers_};
    const Buffer& active_cells = buffers_.get(BufferName::active_cells, s.active * 8);
    const Buffer &cell_codes = buffers_.at(BufferName::cell_codes), &table_offsets = buffers_.at(BufferName::table_offsets);
    const Buffer &edge_masks = buffers_.at(BufferName::edge_masks), &edge_before = buffers_.at(BufferName::edge_before);
    const Buffer& word_vertices = buffers_.at(BufferName::word_vertices);
    const Buffer& vertex_sums = buffers_.at(BufferName::vertex_scan);
    const Buffer* busy_rows = s.busy_rows ? &buffers_.at(BufferName::busy_rows) : nullptr;
    const uint64_t words_per_row = ClassifyVertices::words_per_row(s.row_length);
    rec.timestamp();
    CompactCells{.cell_codes = cell_codes,
                 .table_offsets = table_offsets,
                 .word_active = buffers_.at(BufferName::word_active),
                 .active_sums = buffers_.at(BufferName::active_scan),
                 .word_simplices = buffers_.at(BufferName::word_simplices),
                 .simplex_sums = buffers_.at(BufferName::simplex_scan),
                 .active_cells = active_cells,
                 .words = s.words,
                 .busy_rows = busy_rows,
                 .rows = s.busy_rows.value_or(0),
                 .words_per_row = words_per_row}
        .record(t);
    rec.timestamp();
    PlaceVertices{.type = s.type,
                  .field = field_for_passes(),
                  .edge_masks = edge_masks,
                  .word_vertices = word_vertices,
                  .vertex_sums = vertex_sums,
                  .positions = out.positions,
                  .edge_of_vertex = out.edge_of_vertex,
                  .vertices = s.vertices,
                  .words = s.words,
                  .busy_rows = busy_rows,
                  .rows = s.busy_rows.value_or(0),
                  .words_per_row = words_per_row}
        .record(t);
    WriteSimplices{.active_cells = active_cells,
                   .cell_codes = cell_codes,
                   .table_offsets = table_offsets,
                   .table_edges = buffers_.at(BufferName::table_edges),
                   .cube_edges = buffers_.at(BufferName::cube_edges),
                   .edge_masks = edge_masks,
                   .edge_before = edge_before,
                   .word_vertices = word_vertices,
                   .vertex_sums = vertex_sums,
                   .simplices = out.simplices,
                   .active = s.active}
        .record(t);
    rec.timestamp();
}

void Engine::record_generation_for_host(Recorder& rec, const SlabTotals& s) {
    const uint64_t d = static_cast<uint64_t>(s.dim);
    const uint64_t bytes[3] = {s.vertices * d * sizeof(float), s.vertices * 8, s.simplices * d * 4};
    const Buffer* host[3] = {&buffers_.get(BufferName::positions, bytes[0]), &buffers_.get(BufferName::edge_of_vertex, bytes[1]),
                             &buffers_.get(BufferName::simplices, bytes[2])};
    if (!staged_) return record_generation(rec, s, {*host[0], *host[1], *host[2]});
    const Buffer* device[3] = {&buffers_.get(BufferName::positions_device, bytes[0]), &buffers_.get(BufferName::edge_of_vertex_device, bytes[1]),
                               &buffers_.get(BufferName::simplices_device, bytes[2])};
    record_generation(rec, s, {*device[0], *device[1], *device[2]});
    for (int k = 0; k < 3; ++k)
        if (bytes[k]) rec.copy(*device[k], 0, *host[k], 0, bytes[k]);
}

}  // namespace isohull::gpu
