// Embedding: a caller's device, command buffer and buffers get exactly the CPU reference's mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include <isohull/cpu/extract.hpp>
#include <isohull/vulkan/embed.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

struct CallerDevice {
    vk::raii::Context loader;
    vk::raii::Instance instance{nullptr};
    vk::raii::PhysicalDevice physical{nullptr};
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};
    uint32_t family = 0;

    CallerDevice() {
        vk::ApplicationInfo app("isohull-test", 1, nullptr, 0, VK_API_VERSION_1_2);
        instance = vk::raii::Instance(loader, vk::InstanceCreateInfo({}, &app));
        physical = std::move(vk::raii::PhysicalDevices(instance)[0]);
        const auto families = physical.getQueueFamilyProperties();
        while (!(families[family].queueFlags & vk::QueueFlagBits::eCompute)) ++family;
        const float priority = 1;
        vk::DeviceQueueCreateInfo q({}, family, 1, &priority);
        vk::StructureChain<vk::DeviceCreateInfo, vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features> chain;
        chain.get<vk::DeviceCreateInfo>().setQueueCreateInfos(q);
        isohull::enable_vulkan_features(chain.get<vk::PhysicalDeviceFeatures2>(), chain.get<vk::PhysicalDeviceVulkan11Features>(),
                                       chain.get<vk::PhysicalDeviceVulkan12Features>());
        device = vk::raii::Device(physical, chain.get<vk::DeviceCreateInfo>());
        queue = device.getQueue(family, 0);
    }

    // A host-visible buffer, mapped.
    struct Mapped {
        vk::raii::Buffer buffer{nullptr};
        vk::raii::DeviceMemory memory{nullptr};
        void* data = nullptr;
    };
    Mapped mapped(vk::DeviceSize size, vk::BufferUsageFlags usage) {
        Mapped m;
        m.buffer = vk::raii::Buffer(device, vk::BufferCreateInfo({}, std::max<vk::DeviceSize>(size, 16), usage));
        const auto req = m.buffer.getMemoryRequirements();
        const auto props = physical.getMemoryProperties();
        uint32_t t = 0;
        const auto want = vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;
        while (!((req.memoryTypeBits >> t) & 1) || (props.memoryTypes[t].propertyFlags & want) != want) ++t;
        m.memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(req.size, t));
        m.buffer.bindMemory(*m.memory, 0);
        m.data = m.memory.mapMemory(0, VK_WHOLE_SIZE);
        return m;
    }
};

// Prepares and records `field`'s mesh into buffers of the caller's, runs it and compares
// them with extract_cpu's. With resident_values, prepare(options) on the field already on the
// device instead, `field` (with those values) the CPU's.
void expect_cpu_mesh(CallerDevice& caller, VulkanEmbeddedExtractor& extractor, const ScalarField& field, const ExtractOptions& options = {.isovalue = 0.1},
                     bool resident = false) {
    const GridShape& s = field.shape;
    const Mesh cpu = extract_cpu(field, options);
    ASSERT_TRUE(test::valid_mesh(cpu, s)) << s.dim << "D";
    const VulkanMeshSizes sizes = resident ? extractor.prepare(options) : extractor.prepare(field, options);
    ASSERT_EQ(sizes.vertices, cpu.num_vertices());
    ASSERT_EQ(sizes.simplices, cpu.num_simplices());
    auto vb = caller.mapped(sizes.position_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eVertexBuffer);
    auto ib = caller.mapped(sizes.index_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eIndexBuffer);
    vk::raii::CommandPool pool(caller.device, vk::CommandPoolCreateInfo({}, caller.family));
    vk::raii::CommandBuffers cmds(caller.device, vk::CommandBufferAllocateInfo(*pool, vk::CommandBufferLevel::ePrimary, 1));
    cmds[0].begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    extractor.record(*cmds[0], *vb.buffer, 0, *ib.buffer, 0);
    const vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cmds[0].pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {}, to_host, nullptr, nullptr);
    cmds[0].end();
    vk::raii::Fence fence(caller.device, vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmds[0];
    caller.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    ASSERT_EQ(caller.device.waitForFences(*fence, VK_TRUE, UINT64_MAX), vk::Result::eSuccess);
    EXPECT_EQ(std::memcmp(vb.data, cpu.positions.data(), sizes.position_bytes()), 0) << s.dim << "D positions";
    const auto* idx = static_cast<const uint32_t*>(ib.data);
    for (size_t i = 0; i < cpu.simplices.size(); ++i) ASSERT_EQ(idx[i], cpu.simplices[i]) << s.dim << "D index " << i;
}

TEST(VulkanEmbed, CallersBuffersGetTheCpuMesh) {
    CallerDevice caller;
    VulkanEmbeddedExtractor extractor({*caller.instance, *caller.physical, *caller.device, caller.family, *caller.queue});
    for (const GridShape& s : {test::shape_of({29, 23, 17}), test::shape_of({9, 8, 7, 6}), test::shape_of({3, 3, 4, 3, 3})}) {
        const auto v = test::random_values<float>(s, 9 + s.dim);
        expect_cpu_mesh(caller, extractor, ScalarField::dense(s, ScalarType::f32, v.data()));
    }
    EXPECT_THROW(extractor.record(VK_NULL_HANDLE, VK_NULL_HANDLE, 0, VK_NULL_HANDLE, 0), std::logic_error);  // not prepared
    // What only the host can finish (core/axis_coordinates.hpp) is refused, not drawn wrong.
    GridShape rectilinear = test::shape_of({4, 3, 3});
    rectilinear.coordinates[0] = {0, 1, 5, 6};
    GridShape mirrored = test::shape_of({4, 3, 3});
    mirrored.spacing[2] = -1;
    const std::vector<float> v(36, 0.0f);
    for (const GridShape& s : {rectilinear, mirrored})
        EXPECT_THROW(extractor.prepare(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.1}), std::invalid_argument);
}

// Another isovalue of the field on the device (a renderer's isovalue drag): nothing uploaded,
// the caller's values changed meanwhile, and the CPU's mesh of the values that were uploaded.
TEST(VulkanEmbed, OtherIsovaluesOfTheFieldOnTheDevice) {
    CallerDevice caller;
    VulkanEmbeddedExtractor extractor({*caller.instance, *caller.physical, *caller.device, caller.family, *caller.queue});
    EXPECT_THROW(extractor.prepare({.isovalue = 0.1}), std::logic_error);  // no field yet
    for (const GridShape& s : {test::shape_of({29, 23, 17}), test::shape_of({9, 8, 7, 6}), test::shape_of({3, 3, 4, 3, 3})}) {
        const auto v = test::random_values<float>(s, 19 + s.dim);
        auto changing = v;
        const ScalarField uploaded = ScalarField::dense(s, ScalarType::f32, changing.data());
        const ScalarField kept = ScalarField::dense(s, ScalarType::f32, v.data());
        expect_cpu_mesh(caller, extractor, uploaded);
        std::fill(changing.begin(), changing.end(), 7.0f);  // gone from the host: the device's copy is used
        for (const ExtractOptions& o : {ExtractOptions{.isovalue = -0.2}, ExtractOptions{.isovalue = 0.3, .pure_hull = true}, ExtractOptions{.isovalue = 0.1}})
            expect_cpu_mesh(caller, extractor, kept, o, true);
    }
    // A refused field replaces the one on the device with none.
    GridShape mirrored = test::shape_of({4, 3, 3});
    mirrored.spacing[2] = -1;
    const std::vector<float> v(36, 0.0f);
    EXPECT_THROW(extractor.prepare(ScalarField::dense(mirrored, ScalarType::f32, v.data()), {.isovalue = 0.1}), std::invalid_argument);
    EXPECT_THROW(extractor.prepare({.isovalue = 0.1}), std::logic_error);
}

// Out of device memory (injected, ISOHULL_VULKAN_FAULT: no buffer over 2 MiB) for a grid's one
// pass: a clear error, with no smaller slabs to retry in, and the same extractor then embeds a
// grid that fits.
TEST(VulkanEmbed, OutOfDeviceMemoryIsAClearErrorAndTheExtractorStaysUsable) {
    CallerDevice caller;
    setenv("ISOHULL_VULKAN_FAULT", "oom-above=2097152", 1);  // read when the extractor's context is made
    VulkanEmbeddedExtractor extractor({*caller.instance, *caller.physical, *caller.device, caller.family, *caller.queue});
    unsetenv("ISOHULL_VULKAN_FAULT");
    const GridShape big = test::centered_cube(3, 96);  // 3.5 MB of floats
    const auto values = test::squared_distance<float>(big);
    std::string error = "no error";
    try {
        extractor.prepare(ScalarField::dense(big, ScalarType::f32, values.data()), {.isovalue = 0.1});
    } catch (const std::runtime_error& e) {
        error = e.what();
    }
    EXPECT_NE(error.find("out of memory for a buffer of"), std::string::npos) << error;
    EXPECT_NE(error.find("runs in one pass"), std::string::npos) << error;
    EXPECT_THROW(extractor.record(VK_NULL_HANDLE, VK_NULL_HANDLE, 0, VK_NULL_HANDLE, 0), std::logic_error);  // nothing prepared
    const GridShape small = test::shape_of({29, 23, 17});
    const auto v = test::random_values<float>(small, 12);
    expect_cpu_mesh(caller, extractor, ScalarField::dense(small, ScalarType::f32, v.data()));
}

}  // namespace
}  // namespace isohull
