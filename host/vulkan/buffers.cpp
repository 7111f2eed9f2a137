#include "buffers.hpp"

#include <stdexcept>
#include <string>

namespace isohull::gpu {

namespace {

// The names are ordered: host memory first (buffers.hpp).
Memory memory_of(BufferName name) { return name >= BufferName::field_device ? Memory::device : Memory::host; }

}  // namespace

Buffer& BufferPool::get(BufferName name, uint64_t bytes, uint32_t index) {
    const uint64_t limit = context_.properties().limits.maxStorageBufferRange;
    if (bytes > limit)
        throw std::runtime_error("grid too large for one pass on " + context_.device_name() + ": a buffer of " + std::to_string(bytes) +
                                 " bytes exceeds the binding limit (" + std::to_string(limit) + ") even in slabs");
    auto& slot = buffers_[{name, index}];
    if (!slot || slot->size() < bytes) {
        if (slot) ++replaced_;
        slot.reset();  // freed before the larger one is made
        slot.emplace(context_, bytes, memory_of(name));
    }
    return *slot;
}

Buffer& BufferPool::at(BufferName name, uint32_t index) {
    const auto it = buffers_.find({name, index});
    if (it == buffers_.end() || !it->second) throw std::logic_error("vulkan: a buffer read before it was made");
    return *it->second;
}

}  // namespace isohull::gpu
