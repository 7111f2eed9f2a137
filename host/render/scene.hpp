// What the offscreen renderer (offscreen.cpp) and the viewer (host/view/) draw alike: the
// camera, the render pass, the surface and volume pipelines, the GPU's vertex normals and the
// volume's back-to-front cells. Both draw through these, so a viewer's screenshot is the
// picture `isohull render` makes of the same scene. Internal to the programs (not installed).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan_raii.hpp>

#include <isohull/core/grid.hpp>
#include <isohull/render/render.hpp>

namespace isohull::render {

constexpr std::array<float, 4> kBackground = {0.08f, 0.09f, 0.12f, 0.0f};  // alpha 0: not the surface
constexpr vk::Format kDepth = vk::Format::eD32Sfloat;

// An instance with, when asked, the Khronos validation layer and synchronization validation,
// whose warnings and errors are kept in `messages` (a renderer fails on the first).
struct Instance {
    std::vector<std::string> messages;  // first: the messenger writes here until it is destroyed, after the device
    vk::raii::Context loader;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    Instance(const char* application, bool validate, std::vector<const char*> extensions = {});
    void throw_on_messages() const;  // std::runtime_error "Vulkan validation: <the first> (and N more)"
};

uint32_t memory_type(const vk::raii::PhysicalDevice& physical, uint32_t bits, vk::MemoryPropertyFlags wanted);

// A buffer with memory of its own (host-visible where asked: uploads and readback).
struct Buffer {
    vk::raii::DeviceMemory memory{nullptr};
    vk::raii::Buffer buffer{nullptr};
    vk::DeviceSize bytes = 0;
    Buffer() = default;
    Buffer(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, vk::DeviceSize bytes, vk::BufferUsageFlags usage,
           vk::MemoryPropertyFlags memory);
    void write(const void* data, size_t bytes) const;  // host-visible, coherent memory only
};

// A 2D image with its memory and a view (a colour or depth attachment).
struct Image {
    vk::raii::DeviceMemory memory{nullptr};
    vk::raii::Image image{nullptr};
    vk::raii::ImageView view{nullptr};
    Image() = default;
    Image(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, uint32_t width, uint32_t height, vk::Format format, vk::ImageUsageFlags usage,
          vk::ImageAspectFlags aspect);
};

struct Box {
    glm::vec3 lo{0}, hi{0};
};
Box bounds_of(std::span<const float> positions);  // 3 floats a point; empty: a point at 0
Box frame_box(const RenderOptions& o, std::span<const float> positions);  // o.frame, else the points' bounds

// The camera (Vulkan clip space: y down, depth 0 to 1) looking at the box's centre moved by
// `pan` (in the box's radii, along the view's right and up).
struct View {
    glm::mat4 view_projection;
    glm::vec3 eye;
    float radius;  // of the box's bounding sphere
};
View view_of(const Box& box, const Camera& c, uint32_t width, uint32_t height, glm::vec2 pan = glm::vec2(0));

// One colour attachment (`color`, ending in `final_layout`) and a depth one, cleared.
vk::raii::RenderPass make_render_pass(const vk::raii::Device& device, vk::Format color, vk::ImageLayout final_layout);

struct Pipeline {
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
};
// Viewport and scissor are dynamic (set_viewport): one pipeline for every window size.
// Surfaces: positions (binding 0, 3 floats) and vertex_normals' normals (binding 1), indexed.
Pipeline surface_pipeline(const vk::raii::Device& device, const vk::raii::RenderPass& pass);
// Volumes: sorted_cells' 16 floats an instance, 12 vertices each.
Pipeline volume_pipeline(const vk::raii::Device& device, const vk::raii::RenderPass& pass);
void set_viewport(const vk::raii::CommandBuffer& cmd, uint32_t width, uint32_t height);
void push_camera(const vk::raii::CommandBuffer& cmd, const Pipeline& p, const View& view);

// Vertex normals on the GPU: each triangle adds its area-weighted normal to its corners, in
// fixed point (integers, so the sums do not depend on the order the GPU adds them in). The
// weight's unit is the square of `cell_diagonal`, an upper bound of the triangles' edges.
class VertexNormals {
public:
    explicit VertexNormals(const vk::raii::Device& device);
    // Records into `cmd` (outside a render pass): normals (3 int32 a vertex) cleared, filled from
    // positions (3 floats a vertex) and indices (3 uint32 a triangle), then a barrier to vertex
    // input. The buffers need storage usage. The descriptor set is rewritten: the previous
    // recording must have completed.
    void record(const vk::raii::CommandBuffer& cmd, vk::Buffer positions, vk::Buffer indices, vk::Buffer normals, uint64_t vertices, uint64_t triangles,
                double cell_diagonal);

private:
    const vk::raii::Device& device_;
    vk::raii::DescriptorSetLayout set_layout_{nullptr};
    vk::raii::PipelineLayout layout_{nullptr};
    vk::raii::Pipeline pipeline_{nullptr};
    vk::raii::DescriptorPool pool_{nullptr};
    vk::raii::DescriptorSet set_{nullptr};
};
double longest_edge(const Mesh& mesh);  // the cell diagonal where the grid's is not known

// A 3D interval volume's cells for volume_pipeline, back to front from the view's eye by the
// distance of their centroids (ties by index: the same picture every run): 4 corners, the
// band's colour and its extinction (`density` per bounding radius, times the band's opacity in
// `opacity` where given: the viewer's transfer function; a band of opacity 0 is left out).
std::vector<float> sorted_cells(const SolidMesh& mesh, int bands, const View& view, double density, std::span<const float> opacity = {});
glm::vec3 band_colour(int32_t band, int bands);  // blue, green, yellow, red over the bands

// render's option checks, shared with the viewer.
void check_camera(const Camera& c);

}  // namespace isohull::render
