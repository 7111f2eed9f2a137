// The Vulkan layer, written once: instance, device, buffers, compute kernels and command
// recording, with RAII (Vulkan-Hpp's raii handles). Nothing above this file creates or destroys
// a Vulkan object itself. Internal to host/vulkan.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace isohull::gpu {

struct ContextOptions {
    std::string device;       // name substring or index; empty: ISOHULL_VULKAN_DEVICE, else the best
    bool validation = false;  // Khronos validation with synchronization validation
    double timeout_seconds = 300;  // VulkanOptions::timeout_seconds
    int rank_on_node = 0;          // VulkanOptions::rank_on_node
};

// The device to take with none named: each device's type rank (0 discrete, 1 integrated, 2
// virtual, 3 CPU, 4 other; -1 without the features), and of the usable ones of the best rank
// the (rank_on_node mod their number)-th; -1 where none is usable.
int pick_device(const std::vector<int>& type_ranks, int rank_on_node);

// A buffer the device could not allocate (VK_ERROR_OUT_OF_DEVICE_MEMORY or _HOST_MEMORY): a
// type of its own, so that the extractor can retry in smaller slabs.
struct OutOfDeviceMemory : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Faults injected for the tests of their handling, from ISOHULL_VULKAN_FAULT: "oom-above=N"
// (buffers of more than N bytes fail to allocate), "device-lost" (every submission reports
// the device lost), "hang" (submissions never finish: nothing is submitted, the fence is
// waited for, with ISOHULL_VULKAN_TIMEOUT seconds if set).
struct InjectedFaults {
    uint64_t oom_above = 0;
    bool device_lost = false, hang = false;
    static InjectedFaults from_environment();
};

// The physical devices the loader lists (name, whether it is a software rasterizer such as
// lavapipe). Throws std::runtime_error when no Vulkan loader or driver is there.
struct DeviceDescription {
    std::string name;
    vk::PhysicalDeviceType type;
};
std::vector<DeviceDescription> list_devices();

class Context {
public:
    explicit Context(const ContextOptions& options);
    // A caller's instance and device (embedding), made through the system's Vulkan loader: used,
    // never destroyed. The device must have the features of embed.hpp enabled.
    struct Borrowed {
        VkInstance instance;
        VkPhysicalDevice physical_device;
        VkDevice device;
        uint32_t queue_family;
        VkQueue queue;
    };
    explicit Context(const Borrowed& handles);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const vk::raii::Device& device() const { return device_; }
    const vk::raii::Queue& queue() const { return queue_; }
    uint32_t queue_family() const { return queue_family_; }
    const vk::PhysicalDeviceProperties& properties() const { return properties_; }
    const std::string& device_name() const { return device_name_; }
    uint32_t subgroup_size() const { return subgroup_size_; }
    bool software() const { return properties_.deviceType == vk::PhysicalDeviceType::eCpu; }
    uint32_t host_memory_type() const { return host_memory_type_; }
    uint32_t device_memory_type() const { return device_memory_type_; }
    // One kind of memory for everything (lavapipe, integrated GPUs, resizable BAR): buffers
    // the host touches are then read and written by the device at full speed too.
    bool unified_memory() const { return host_memory_type_ == device_memory_type_; }
    bool borrowed() const { return borrowed_; }
    // 64-bit atomics on storage buffers enabled (devices made here, where the device has them).
    bool int64_atomics() const { return int64_atomics_; }

    // Uploads ahead of the passes (Engine::prefetch): a timeline semaphore their copies signal
    // and the passes wait for, on devices made here that have timeline semaphores (Vulkan 1.2
    // requires them; null on a caller's device), and the queue the copies go to: a queue family
    // of transfers alone where the device has one and its memory is not unified (a copy engine
    // beside the compute units), else the compute queue. Buffers are then shared by both
    // families (concurrent sharing).
    const vk::raii::Semaphore& upload_timeline() const { return upload_timeline_; }
    const vk::raii::Queue& upload_queue() const { return upload_family_ == queue_family_ ? queue_ : upload_queue_; }
    uint32_t upload_family() const { return upload_family_; }
    const std::vector<uint32_t>& sharing_families() const { return sharing_families_; }
    // Held around every vkQueueSubmit: the copies ahead are submitted from a thread of their own,
    // and a queue is externally synchronized.
    std::unique_lock<std::mutex> lock_queues() const { return std::unique_lock(queue_mutex_); }
    // Recorder::submit's submissions so far, each a wait of the host for the device.
    uint64_t submissions() const { return submissions_.load(); }
    void count_submission() const { ++submissions_; }

    // Validation messages (warnings and errors) since the last call.
    std::vector<std::string> take_validation_messages();
    const InjectedFaults& faults() const { return faults_; }
    // How long a submission may take (UINT64_MAX: no limit), in nanoseconds.
    uint64_t timeout_ns() const { return timeout_ns_; }

private:
    void create_instance(bool validation);
    void create_device();
    void finish_setup();
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT*, void*);

    vk::raii::Context loader_;
    vk::raii::Instance instance_{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger_{nullptr};
    vk::raii::PhysicalDevice physical_{nullptr};
    vk::raii::Device device_{nullptr};
    vk::raii::Queue queue_{nullptr};
    uint32_t queue_family_ = 0;
    vk::raii::Queue upload_queue_{nullptr};  // only with a family of its own
    uint32_t upload_family_ = 0;
    std::vector<uint32_t> sharing_families_;  // both families where they differ, else empty
    vk::raii::Semaphore upload_timeline_{nullptr};
    mutable std::mutex queue_mutex_;
    mutable std::atomic<uint64_t> submissions_{0};
    uint32_t host_memory_type_ = 0, device_memory_type_ = 0;
    vk::PhysicalDeviceProperties properties_;
    std::string device_name_;
    uint32_t subgroup_size_ = 0;
    bool borrowed_ = false;
    bool int64_atomics_ = false;
    InjectedFaults faults_ = InjectedFaults::from_environment();
    uint64_t timeout_ns_ = UINT64_MAX;
    std::mutex messages_mutex_;
    std::vector<std::string> messages_;
};

// A storage buffer. Host buffers live in host-visible coherent memory, mapped for their
// lifetime: what the host writes or reads (uniforms, the field, tables, the outputs). Device
// buffers live in device-local memory: the passes' scratch arrays, which the host only fills
// and reads through Recorder::fill and Recorder::copy. Where the memory is unified both are
// the same memory (lavapipe's only type is device-local and host-visible).
enum class Memory { host, device };

class Buffer {
public:
    Buffer(const Context& context, vk::DeviceSize bytes, Memory memory = Memory::host);
    vk::Buffer handle() const { return *buffer_; }
    vk::DeviceSize size() const { return size_; }
    void* data() const { return mapped_; }
    template <class T>
    T* as() const { return static_cast<T*>(mapped_); }

private:
    vk::DeviceSize size_;
    vk::raii::Buffer buffer_;
    vk::raii::DeviceMemory memory_{nullptr};
    void* mapped_ = nullptr;
};

// A storage buffer binding: one of ours, or a caller's (embedding, see embed.hpp).
struct BufferRef {
    vk::Buffer handle;
    vk::DeviceSize offset = 0;
    vk::DeviceSize range = VK_WHOLE_SIZE;
    BufferRef(const Buffer& b) : handle(b.handle()) {}
    BufferRef(const Buffer* b) : handle(b->handle()) {}
    BufferRef(vk::Buffer h, vk::DeviceSize o, vk::DeviceSize r) : handle(h), offset(o), range(r) {}
};

// One compute pipeline: binding 0 a uniform buffer, bindings 1..storage storage buffers, and
// the push constant block of shaders/common.glsl.
class Kernel {
public:
    Kernel(const Context& context, std::span<const uint32_t> spirv, uint32_t storage_bindings);
    const vk::raii::Pipeline& pipeline() const { return pipeline_; }
    const vk::raii::PipelineLayout& layout() const { return layout_; }
    const vk::raii::DescriptorSetLayout& set_layout() const { return set_layout_; }
    uint32_t storage_bindings() const { return storage_bindings_; }

private:
    uint32_t storage_bindings_;
    vk::raii::DescriptorSetLayout set_layout_{nullptr};
    vk::raii::PipelineLayout layout_{nullptr};
    vk::raii::ShaderModule module_{nullptr};
    vk::raii::Pipeline pipeline_{nullptr};
};

// Records dispatches into one command buffer, each followed by a global compute barrier,
// with timestamps between named stages; submit() runs it and waits.
class Recorder {
public:
    Recorder(const Context& context, uint32_t max_dispatches, uint32_t max_timestamps);
    // Into a caller's command buffer, already begun (embedding): no timestamps, no submit().
    Recorder(const Context& context, vk::CommandBuffer external, uint32_t max_dispatches);
    // The last barrier of an external recording: shader writes to vertex input and index reads.
    void finish_for_drawing();
    // Dispatches ceil(count / per_group) workgroups (as a 2D grid within the device's limits)
    // with push constants {count, first}.
    void dispatch(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, uint64_t count,
                  uint64_t per_group = 256, uint64_t first = 0);
    // The same with the workgroups in `groups` (three uint32s, DispatchArgs wrote them), and
    // {count, first} pushed as given: `count` bounds what the passes before found.
    void dispatch_indirect(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, const Buffer& groups, uint64_t count,
                           uint64_t first = 0);
    // Transfers, each ordered after the dispatches before it and before those after it.
    void fill(const Buffer& buffer, vk::DeviceSize offset, vk::DeviceSize size, uint32_t value);
    void copy(const Buffer& from, vk::DeviceSize from_offset, const Buffer& to, vk::DeviceSize to_offset, vk::DeviceSize size);
    void timestamp();
    // A timestamp, unless the last command recorded was one: an interval's start that is also
    // the end of the one before. Returns its index (submit()'s interval k begins at timestamp k).
    uint32_t mark();
    // Ends with a barrier that makes the shaders' writes visible to the host, submits, waits.
    // With wait_upload, the commands first wait for Context::upload_timeline to reach it (a
    // copy ahead, Engine::prefetch). Returns the intervals between timestamps in milliseconds.
    std::vector<double> submit(uint64_t wait_upload = 0);

private:
    void bind(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, uint64_t count, uint64_t first);
    void launch(uint64_t gx, uint64_t gy, uint64_t gz);
    void after_pass();
    // Commands on cmd_ go through the device's function pointers, as the raii handles' do.
    const vk::raii::DeviceDispatcher& dispatcher() const { return *context_.device().getDispatcher(); }

    const Context& context_;
    vk::raii::CommandPool pool_{nullptr};
    vk::raii::CommandBuffers commands_{nullptr};
    vk::CommandBuffer cmd_;  // ours (commands_[0]) or the caller's
    vk::raii::DescriptorPool descriptors_{nullptr};
    vk::raii::QueryPool queries_{nullptr};
    std::vector<vk::raii::DescriptorSet> sets_;
    uint32_t timestamps_ = 0, max_timestamps_ = 0;
    bool just_stamped_ = false;
};

}  // namespace isohull::gpu
