#include "context.hpp"

#include <isohull/vulkan/embed.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <stdexcept>

namespace isohull::gpu {

namespace {

constexpr uint32_t kApiVersion = VK_API_VERSION_1_2;

// The features every isohull shader needs (64-bit integers and doubles, 8- and 16-bit storage).
bool has_required_features(const vk::raii::PhysicalDevice& pd) {
    const auto chain = pd.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features>();
    const auto& f = chain.get<vk::PhysicalDeviceFeatures2>().features;
    const auto& f11 = chain.get<vk::PhysicalDeviceVulkan11Features>();
    const auto& f12 = chain.get<vk::PhysicalDeviceVulkan12Features>();
    // classify_vertices turns signs into bits with subgroup ballots.
    const auto props = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceVulkan11Properties>();
    const auto& p11 = props.get<vk::PhysicalDeviceVulkan11Properties>();
    const bool ballots = (p11.subgroupSupportedStages & vk::ShaderStageFlagBits::eCompute) &&
                         (p11.subgroupSupportedOperations & vk::SubgroupFeatureFlagBits::eBallot);
    return f.shaderInt64 && f.shaderFloat64 && f.shaderInt16 && f11.storageBuffer16BitAccess && f12.storageBuffer8BitAccess &&
           f12.shaderInt8 && ballots;
}

void require_features(const vk::raii::PhysicalDevice& pd) {
    if (!has_required_features(pd))
        throw std::runtime_error(std::string("Vulkan device ") + pd.getProperties().deviceName.data() +
                                 " lacks 64-bit integers, doubles, 8/16-bit storage or subgroup ballots in compute shaders");
}

int type_rank(vk::PhysicalDeviceType t) {
    switch (t) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return 0;
        case vk::PhysicalDeviceType::eIntegratedGpu: return 1;
        case vk::PhysicalDeviceType::eVirtualGpu: return 2;
        case vk::PhysicalDeviceType::eCpu: return 3;
        default: return 4;
    }
}

// The device `wanted` names: an index, or a substring of its name.
size_t named_device(const std::vector<vk::raii::PhysicalDevice>& devices, const std::string& wanted) {
    const bool numeric = std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; });
    for (size_t i = 0; i < devices.size(); ++i) {
        const std::string name = devices[i].getProperties().deviceName.data();
        if (numeric ? std::stoul(wanted) == i : name.find(wanted) != std::string::npos) {
            require_features(devices[i]);
            return i;
        }
    }
    std::string names;
    for (size_t i = 0; i < devices.size(); ++i) names += (i ? ", " : "") + std::to_string(i) + ": " + devices[i].getProperties().deviceName.data();
    throw std::runtime_error("no Vulkan device matches '" + wanted + "' (devices: " + names + ")");
}

// A device of the best type (discrete, integrated, virtual, CPU) with the features: pick_device's.
size_t best_device(const std::vector<vk::raii::PhysicalDevice>& devices, int rank_on_node) {
    std::vector<int> ranks;
    for (const auto& d : devices) ranks.push_back(has_required_features(d) ? type_rank(d.getProperties().deviceType) : -1);
    const int chosen = pick_device(ranks, rank_on_node);
    if (chosen < 0) throw std::runtime_error("no Vulkan device with 64-bit integers, doubles, 8/16-bit storage and subgroup ballots in compute shaders");
    return static_cast<size_t>(chosen);
}

// A queue family with compute and timestamps (the pass times come from device timestamps).
uint32_t compute_queue_family(const vk::raii::PhysicalDevice& pd, const std::string& name) {
    const auto families = pd.getQueueFamilyProperties();
    for (uint32_t q = 0; q < families.size(); ++q)
        if ((families[q].queueFlags & vk::QueueFlagBits::eCompute) && families[q].timestampValidBits > 0) return q;
    throw std::runtime_error("Vulkan device " + name + " has no compute queue with timestamps");
}

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const vk::raii::Context& loader, const std::string& layer) {
    for (const auto& l : loader.enumerateInstanceLayerProperties())
        if (layer == l.layerName.data()) return true;
    return false;
}

}  // namespace

std::vector<DeviceDescription> list_devices() {
    vk::raii::Context loader;
    vk::ApplicationInfo app("isohull", 1, nullptr, 0, kApiVersion);
    vk::raii::Instance instance(loader, vk::InstanceCreateInfo({}, &app));
    std::vector<DeviceDescription> out;
    for (const auto& pd : instance.enumeratePhysicalDevices()) {
        const auto p = pd.getProperties();
        out.push_back({p.deviceName.data(), p.deviceType});
    }
    return out;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        auto* self = static_cast<Context*>(user);
        std::lock_guard lock(self->messages_mutex_);
        self->messages_.emplace_back(data->pMessage ? data->pMessage : "(no message)");
    }
    return VK_FALSE;
}

InjectedFaults InjectedFaults::from_environment() {
    InjectedFaults f;
    const char* v = std::getenv("ISOHULL_VULKAN_FAULT");
    const std::string s = v ? v : "";
    if (s.rfind("oom-above=", 0) == 0) f.oom_above = std::strtoull(s.c_str() + 10, nullptr, 10);
    f.device_lost = s == "device-lost";
    f.hang = s == "hang";
    return f;
}

int pick_device(const std::vector<int>& type_ranks, int rank_on_node) {
    int best = -1;
    for (const int r : type_ranks)
        if (r >= 0 && (best < 0 || r < best)) best = r;
    std::vector<int> candidates;
    for (size_t i = 0; i < type_ranks.size(); ++i)
        if (best >= 0 && type_ranks[i] == best) candidates.push_back(static_cast<int>(i));
    if (candidates.empty()) return -1;
    return candidates[static_cast<size_t>(std::max(rank_on_node, 0)) % candidates.size()];
}

Context::Context(const ContextOptions& options) {
    double timeout = options.timeout_seconds;
    if (const char* env = std::getenv("ISOHULL_VULKAN_TIMEOUT")) timeout = std::strtod(env, nullptr);
    if (timeout > 0) timeout_ns_ = timeout < 1e9 ? static_cast<uint64_t>(timeout * 1e9) : UINT64_MAX;
    create_instance(options.validation);
    auto devices = instance_.enumeratePhysicalDevices();
    if (devices.empty()) throw std::runtime_error("no Vulkan device");
    std::string wanted = options.device;
    if (wanted.empty())
        if (const char* env = std::getenv("ISOHULL_VULKAN_DEVICE")) wanted = env;
    physical_ = std::move(devices[wanted.empty() ? best_device(devices, options.rank_on_node) : named_device(devices, wanted)]);
    finish_setup();
    queue_family_ = compute_queue_family(physical_, device_name_);
    create_device();
}

void Context::create_instance(bool validation) {
    vk::ApplicationInfo app("isohull", 1, "isohull", 1, kApiVersion);
    std::vector<const char*> layers, extensions;
    const vk::ValidationFeatureEnableEXT sync = vk::ValidationFeatureEnableEXT::eSynchronizationValidation;
    vk::ValidationFeaturesEXT features(sync);
    vk::DebugUtilsMessengerCreateInfoEXT messenger_info(
        {}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
        vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation |
            vk::DebugUtilsMessageTypeFlagBitsEXT::ePerformance,
        &Context::on_message, this);
    vk::InstanceCreateInfo info({}, &app);
    if (validation) {
        if (!has_layer(loader_, kValidationLayer))
            throw std::runtime_error("Vulkan validation requested, but VK_LAYER_KHRONOS_validation is not installed (Debian: vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        // Chained into the instance too, so that its creation and destruction are validated.
        features.pNext = &messenger_info;
        info.pNext = &features;
    }
    info.setPEnabledLayerNames(layers);
    info.setPEnabledExtensionNames(extensions);
    instance_ = vk::raii::Instance(loader_, info);
    if (validation) messenger_ = vk::raii::DebugUtilsMessengerEXT(instance_, messenger_info);
}

// A queue family of transfers alone (sparse binding aside; not compute, graphics or video): a
// copy engine that can run beside the compute units. Else the compute family.
uint32_t upload_queue_family(const vk::raii::PhysicalDevice& pd, uint32_t compute_family) {
    const auto families = pd.getQueueFamilyProperties();
    const vk::QueueFlags transfer_only = vk::QueueFlagBits::eTransfer | vk::QueueFlagBits::eSparseBinding;
    for (uint32_t q = 0; q < families.size(); ++q) {
        const vk::QueueFlags flags = families[q].queueFlags;
        if ((flags & vk::QueueFlagBits::eTransfer) && !(flags & ~transfer_only)) return q;
    }
    return compute_family;
}

void Context::create_device() {
    const float priority = 1.0f;
    // With unified memory nothing is copied ahead to the device (but under VulkanOptions::staging,
    // a test's path, which the compute queue serves).
    upload_family_ = unified_memory() ? queue_family_ : upload_queue_family(physical_, queue_family_);
    std::vector<vk::DeviceQueueCreateInfo> queue_infos{vk::DeviceQueueCreateInfo({}, queue_family_, 1, &priority)};
    if (upload_family_ != queue_family_) {
        queue_infos.emplace_back(vk::DeviceQueueCreateFlags{}, upload_family_, 1, &priority);
        sharing_families_ = {queue_family_, upload_family_};
    }
    vk::StructureChain<vk::DeviceCreateInfo, vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features>
        chain;
    chain.get<vk::DeviceCreateInfo>().setQueueCreateInfos(queue_infos);
    enable_vulkan_features(chain.get<vk::PhysicalDeviceFeatures2>(), chain.get<vk::PhysicalDeviceVulkan11Features>(),
                           chain.get<vk::PhysicalDeviceVulkan12Features>());
    // The slicer's crossing table (shaders/slice_weld.comp), where the device has them; the
    // uploads ahead, where it has timeline semaphores.
    const auto supported = physical_.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan12Features>();
    const auto& f12 = supported.get<vk::PhysicalDeviceVulkan12Features>();
    int64_atomics_ = f12.shaderBufferInt64Atomics;
    auto& enabled12 = chain.get<vk::PhysicalDeviceVulkan12Features>();
    enabled12.shaderBufferInt64Atomics = int64_atomics_;
    enabled12.timelineSemaphore = f12.timelineSemaphore;
    device_ = vk::raii::Device(physical_, chain.get<vk::DeviceCreateInfo>());
    queue_ = device_.getQueue(queue_family_, 0);
    if (upload_family_ != queue_family_) upload_queue_ = device_.getQueue(upload_family_, 0);
    if (f12.timelineSemaphore) {
        vk::SemaphoreTypeCreateInfo timeline(vk::SemaphoreType::eTimeline, 0);
        upload_timeline_ = vk::raii::Semaphore(device_, vk::SemaphoreCreateInfo({}, &timeline));
    }
}

Context::Context(const Borrowed& h) : borrowed_(true) {
    instance_ = vk::raii::Instance(loader_, h.instance);
    physical_ = vk::raii::PhysicalDevice(instance_, h.physical_device);
    device_ = vk::raii::Device(physical_, h.device);
    queue_ = vk::raii::Queue(device_, h.queue);
    queue_family_ = upload_family_ = h.queue_family;
    require_features(physical_);
    finish_setup();
}

Context::~Context() {
    if (!borrowed_) {
        // The validation layer may report while the device and the instance go: they go while
        // the messages it writes to (members declared after them) are still here. The semaphore
        // goes before its device.
        upload_timeline_.clear();
        device_.clear();
        messenger_.clear();
        instance_.clear();
        return;
    }
    // The caller's handles: let go of them without destroying them.
    (void)queue_.release();
    (void)device_.release();
    (void)physical_.release();
    (void)instance_.release();
}

void Context::finish_setup() {
    properties_ = physical_.getProperties();
    device_name_ = properties_.deviceName.data();
    subgroup_size_ = physical_.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceVulkan11Properties>()
                         .get<vk::PhysicalDeviceVulkan11Properties>()
                         .subgroupSize;
    // Device memory: the device-local type on the largest heap. Host memory: host-visible and
    // coherent, on that same type when it is host-visible too (unified memory, resizable BAR),
    // else the first such type (system memory the device reaches over the bus; a small
    // device-local window such as a 256 MiB BAR would run out).
    const auto memory = physical_.getMemoryProperties();
    const auto host_flags = vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;
    int device = -1, host = -1;
    for (uint32_t t = 0; t < memory.memoryTypeCount; ++t) {
        const auto& type = memory.memoryTypes[t];
        if ((type.propertyFlags & vk::MemoryPropertyFlagBits::eDeviceLocal) &&
            (device < 0 || memory.memoryHeaps[type.heapIndex].size > memory.memoryHeaps[memory.memoryTypes[device].heapIndex].size))
            device = static_cast<int>(t);
    }
    if (device >= 0 && (memory.memoryTypes[device].propertyFlags & host_flags) == host_flags) host = device;
    for (uint32_t t = 0; t < memory.memoryTypeCount && host < 0; ++t)
        if ((memory.memoryTypes[t].propertyFlags & host_flags) == host_flags) host = static_cast<int>(t);
    if (host < 0) throw std::runtime_error("Vulkan device " + device_name_ + " has no host-visible coherent memory");
    host_memory_type_ = static_cast<uint32_t>(host);
    device_memory_type_ = static_cast<uint32_t>(device >= 0 ? device : host);
}

std::vector<std::string> Context::take_validation_messages() {
    std::lock_guard lock(messages_mutex_);
    return std::exchange(messages_, {});
}

Buffer::Buffer(const Context& context, vk::DeviceSize bytes, Memory memory)
    : size_(std::max<vk::DeviceSize>(bytes, 16)),
      buffer_(context.device(), vk::BufferCreateInfo({}, size_,
                                                     vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eUniformBuffer |
                                                         vk::BufferUsageFlagBits::eTransferSrc | vk::BufferUsageFlagBits::eTransferDst |
                                                         vk::BufferUsageFlagBits::eIndirectBuffer,
                                                     context.sharing_families().empty() ? vk::SharingMode::eExclusive : vk::SharingMode::eConcurrent,
                                                     context.sharing_families())) {
    const auto req = buffer_.getMemoryRequirements();
    const uint32_t type = memory == Memory::host ? context.host_memory_type() : context.device_memory_type();
    if (!(req.memoryTypeBits & (1u << type))) throw std::runtime_error("Vulkan device " + context.device_name() + ": no memory type for a buffer");
    const std::string oom = "Vulkan device " + context.device_name() + ": out of memory for a buffer of " + std::to_string(req.size) + " bytes";
    if (context.faults().oom_above && req.size > context.faults().oom_above) throw OutOfDeviceMemory(oom + " (injected)");
    try {
        memory_ = vk::raii::DeviceMemory(context.device(), vk::MemoryAllocateInfo(req.size, type));
    } catch (const vk::OutOfDeviceMemoryError&) {
        throw OutOfDeviceMemory(oom);
    } catch (const vk::OutOfHostMemoryError&) {
        throw OutOfDeviceMemory(oom + " (host memory)");
    }
    buffer_.bindMemory(*memory_, 0);
    if (memory == Memory::host || context.unified_memory()) mapped_ = memory_.mapMemory(0, VK_WHOLE_SIZE);
}

Kernel::Kernel(const Context& context, std::span<const uint32_t> spirv, uint32_t storage_bindings) : storage_bindings_(storage_bindings) {
    std::vector<vk::DescriptorSetLayoutBinding> bindings;
    bindings.emplace_back(0, vk::DescriptorType::eUniformBuffer, 1, vk::ShaderStageFlagBits::eCompute);
    for (uint32_t b = 1; b <= storage_bindings; ++b) bindings.emplace_back(b, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute);
    set_layout_ = vk::raii::DescriptorSetLayout(context.device(), vk::DescriptorSetLayoutCreateInfo({}, bindings));
    const vk::PushConstantRange push(vk::ShaderStageFlagBits::eCompute, 0, 16);
    const vk::DescriptorSetLayout set_layout = *set_layout_;
    layout_ = vk::raii::PipelineLayout(context.device(), vk::PipelineLayoutCreateInfo({}, set_layout, push));
    module_ = vk::raii::ShaderModule(context.device(), vk::ShaderModuleCreateInfo({}, spirv.size_bytes(), spirv.data()));
    const vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module_, "main");
    pipeline_ = vk::raii::Pipeline(context.device(), nullptr, vk::ComputePipelineCreateInfo({}, stage, *layout_));
}

namespace {

// One set a dispatch: a uniform buffer and up to 16 storage buffers.
vk::raii::DescriptorPool descriptor_pool(const Context& context, uint32_t max_dispatches) {
    const std::array<vk::DescriptorPoolSize, 2> sizes = {vk::DescriptorPoolSize(vk::DescriptorType::eUniformBuffer, max_dispatches),
                                                         vk::DescriptorPoolSize(vk::DescriptorType::eStorageBuffer, 16 * max_dispatches)};
    return vk::raii::DescriptorPool(context.device(),
                                    vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, max_dispatches, sizes));
}

}  // namespace

Recorder::Recorder(const Context& context, uint32_t max_dispatches, uint32_t max_timestamps)
    : context_(context), max_timestamps_(max_timestamps) {
    pool_ = vk::raii::CommandPool(context.device(), vk::CommandPoolCreateInfo({}, context.queue_family()));
    commands_ = vk::raii::CommandBuffers(context.device(), vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
    descriptors_ = descriptor_pool(context, max_dispatches);
    queries_ = vk::raii::QueryPool(context.device(), vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, max_timestamps));
    cmd_ = *commands_[0];
    commands_[0].begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    commands_[0].resetQueryPool(*queries_, 0, max_timestamps);
}

Recorder::Recorder(const Context& context, vk::CommandBuffer external, uint32_t max_dispatches) : context_(context), cmd_(external) {
    descriptors_ = descriptor_pool(context, max_dispatches);
    // What our own submissions wrote before is read by these passes.
    const vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eHostWrite,
                                    vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eHost, vk::PipelineStageFlagBits::eComputeShader, {},
                         barrier, nullptr, nullptr, dispatcher());
}

void Recorder::finish_for_drawing() {
    const vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eVertexAttributeRead | vk::AccessFlagBits::eIndexRead);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eVertexInput, {}, barrier, nullptr, nullptr, dispatcher());
}

void Recorder::bind(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, uint64_t count, uint64_t first) {
    just_stamped_ = false;
    if (storage.size() != kernel.storage_bindings()) throw std::logic_error("vulkan: wrong number of buffers for a kernel");
    const vk::DescriptorSetLayout layout = *kernel.set_layout();
    auto sets = vk::raii::DescriptorSets(context_.device(), vk::DescriptorSetAllocateInfo(*descriptors_, layout));
    sets_.push_back(std::move(sets[0]));
    const vk::DescriptorSet set = *sets_.back();
    std::vector<vk::DescriptorBufferInfo> infos;
    infos.reserve(storage.size() + 1);
    infos.emplace_back(uniforms.handle(), 0, VK_WHOLE_SIZE);
    for (const BufferRef& b : storage) infos.emplace_back(b.handle, b.offset, b.range);
    std::vector<vk::WriteDescriptorSet> writes;
    for (uint32_t b = 0; b < infos.size(); ++b)
        writes.emplace_back(set, b, 0, 1, b == 0 ? vk::DescriptorType::eUniformBuffer : vk::DescriptorType::eStorageBuffer, nullptr, &infos[b]);
    context_.device().updateDescriptorSets(writes, nullptr);
    const vk::CommandBuffer cmd = cmd_;
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, *kernel.pipeline(), dispatcher());
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *kernel.layout(), 0, set, nullptr, dispatcher());
    const uint64_t push[2] = {count, first};
    cmd.pushConstants(*kernel.layout(), vk::ShaderStageFlagBits::eCompute, 0, sizeof push, push, dispatcher());
}

void Recorder::launch(uint64_t gx, uint64_t gy, uint64_t gz) {
    const auto& limit = context_.properties().limits.maxComputeWorkGroupCount;
    if (gx > limit[0] || gy > limit[1] || gz > limit[2]) throw std::runtime_error("vulkan: dispatch beyond maxComputeWorkGroupCount");
    const vk::CommandBuffer cmd = cmd_;
    cmd.dispatch(static_cast<uint32_t>(gx), static_cast<uint32_t>(gy), static_cast<uint32_t>(gz), dispatcher());
    after_pass();
}

void Recorder::after_pass() {
    // Every pass reads what the one before wrote.
    const vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eComputeShader, {}, barrier, nullptr, nullptr, dispatcher());
}

void Recorder::dispatch(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, uint64_t count,
                        uint64_t per_group, uint64_t first) {
    if (count == 0) return;
    bind(kernel, uniforms, storage, count, first);
    const uint64_t groups = (count + per_group - 1) / per_group;
    const uint64_t gx = std::min<uint64_t>(groups, context_.properties().limits.maxComputeWorkGroupCount[0]);
    launch(gx, (groups + gx - 1) / gx, 1);
}

void Recorder::dispatch_indirect(const Kernel& kernel, const Buffer& uniforms, std::span<const BufferRef> storage, const Buffer& groups,
                                 uint64_t count, uint64_t first) {
    bind(kernel, uniforms, storage, count, first);
    const vk::CommandBuffer cmd = cmd_;
    const vk::MemoryBarrier args(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eIndirectCommandRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eDrawIndirect, {}, args, nullptr, nullptr, dispatcher());
    cmd.dispatchIndirect(groups.handle(), 0, dispatcher());
    after_pass();
}

void Recorder::fill(const Buffer& buffer, vk::DeviceSize offset, vk::DeviceSize size, uint32_t value) {
    just_stamped_ = false;
    const vk::MemoryBarrier before(vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer, {}, before, nullptr, nullptr, dispatcher());
    cmd_.fillBuffer(buffer.handle(), offset, size, value, dispatcher());
    const vk::MemoryBarrier after(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, after, nullptr, nullptr, dispatcher());
}

void Recorder::copy(const Buffer& from, vk::DeviceSize from_offset, const Buffer& to, vk::DeviceSize to_offset, vk::DeviceSize size) {
    just_stamped_ = false;
    const vk::MemoryBarrier before(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
                                   vk::AccessFlagBits::eTransferRead | vk::AccessFlagBits::eTransferWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer, {}, before, nullptr, nullptr, dispatcher());
    cmd_.copyBuffer(from.handle(), to.handle(), vk::BufferCopy(from_offset, to_offset, size), dispatcher());
    const vk::MemoryBarrier after(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    cmd_.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, after, nullptr, nullptr, dispatcher());
}

void Recorder::timestamp() {
    if (!*queries_) return;  // an external recording has none
    if (timestamps_ >= max_timestamps_) throw std::logic_error("vulkan: too many timestamps");
    commands_[0].writeTimestamp(vk::PipelineStageFlagBits::eComputeShader, *queries_, timestamps_++);
    just_stamped_ = true;
}

uint32_t Recorder::mark() {
    if (!just_stamped_) timestamp();
    return timestamps_ == 0 ? 0 : timestamps_ - 1;
}

std::vector<double> Recorder::submit(uint64_t wait_upload) {
    auto& cmd = commands_[0];
    const vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {},
                        to_host, nullptr, nullptr);
    cmd.end();
    vk::raii::Fence fence(context_.device(), vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmd;
    const std::string device = "Vulkan device " + context_.device_name();
    // A lost device or one that does not finish is an error naming it, never a wait without end.
    vk::Result waited = vk::Result::eSuccess;
    try {
        if (context_.faults().device_lost) throw vk::DeviceLostError("injected");
        vk::SubmitInfo info({}, {}, handle);
        const vk::Semaphore timeline = wait_upload ? *context_.upload_timeline() : vk::Semaphore{};
        const vk::PipelineStageFlags stage = vk::PipelineStageFlagBits::eAllCommands;
        vk::TimelineSemaphoreSubmitInfo values;
        values.setWaitSemaphoreValues(wait_upload);
        if (wait_upload) info.setWaitSemaphores(timeline).setWaitDstStageMask(stage).setPNext(&values);
        if (!context_.faults().hang) {  // hang: the fence never signals
            const auto lock = context_.lock_queues();
            context_.queue().submit(info, *fence);
        }
        context_.count_submission();
        waited = context_.device().waitForFences(*fence, VK_TRUE, context_.timeout_ns());
    } catch (const vk::DeviceLostError&) {
        throw std::runtime_error(device + " was lost (VK_ERROR_DEVICE_LOST); --backend cpu gives the same output");
    }
    if (waited == vk::Result::eTimeout) {
        char s[32];
        std::snprintf(s, sizeof s, "%.9g", static_cast<double>(context_.timeout_ns()) * 1e-9);
        throw std::runtime_error(device + " did not finish its work in " + s + " s, taken as hung (VulkanOptions::timeout_seconds); --backend cpu gives the same output");
    }
    if (waited != vk::Result::eSuccess) throw std::runtime_error(device + ": waiting for the device failed (" + vk::to_string(waited) + ")");
    std::vector<double> ms;
    if (timestamps_ > 1) {
        const auto [result, ticks] = queries_.getResults<uint64_t>(0, timestamps_, timestamps_ * sizeof(uint64_t), sizeof(uint64_t),
                                                                   vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
        const double period = context_.properties().limits.timestampPeriod;
        for (uint32_t t = 1; t < timestamps_; ++t) ms.push_back(static_cast<double>(ticks[t] - ticks[t - 1]) * period * 1e-6);
    }
    return ms;
}

}  // namespace isohull::gpu

namespace isohull {

void enable_vulkan_features(VkPhysicalDeviceFeatures2& features, VkPhysicalDeviceVulkan11Features& features11,
                            VkPhysicalDeviceVulkan12Features& features12) {
    features.features.shaderInt64 = features.features.shaderFloat64 = features.features.shaderInt16 = VK_TRUE;
    features11.storageBuffer16BitAccess = VK_TRUE;
    features12.storageBuffer8BitAccess = VK_TRUE;
    features12.shaderInt8 = VK_TRUE;
}

}  // namespace isohull
