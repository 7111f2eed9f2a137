// The viewer's frame loop. One frame in flight (each frame waits for the one before), so that
// the embedded extractor may classify between frames on the same queue, and buffers may be
// remade or rewritten from the host between frames, with no other synchronisation.
#include "viewer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <isohull/support/clock.hpp>
#include <isohull/support/environment.hpp>

#include "controls.hpp"
#include "gpu.hpp"
#include "panel.hpp"
#include "scene.hpp"
#include "sources.hpp"
#include "window.hpp"

namespace isohull::view {

namespace {

using namespace render;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return 1000 * seconds_since(t); }

// The field's finite values' range: the isovalue slider's.
std::pair<double, double> finite_range(const ScalarField& f) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::array<int64_t, kMaxGridDim> index{};
    const int64_t n = f.shape.num_vertices();
    for (int64_t v = 0; v < n; ++v) {
        const double x = f.value(index);
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
        for (int a = 0; a < f.shape.dim && ++index[a] == f.shape.size[a]; ++a) index[a] = 0;
    }
    return lo <= hi ? std::pair(lo, hi) : std::pair(0.0, 1.0);
}

Controls initial_controls(const ScalarField& field, const ViewOptions& o) {
    Controls c;
    const auto [lo, hi] = finite_range(field);
    c.iso_lo = std::min(lo, o.iso), c.iso_hi = std::max(hi, o.iso), c.iso = o.iso;
    c.camera = c.home = o.camera;
    c.density = o.density;
    c.levels = o.levels;
    c.band_visible.assign(o.levels.empty() ? 0 : o.levels.size() - 1, 1);
    const GridShape& g = field.shape;
    if (g.dim == 4) {
        c.has_time = true;
        const double a = g.coordinate(3, 0), b = g.coordinate(3, g.size[3] - 1);
        c.t_first = std::min(a, b), c.t_last = std::max(a, b);
        c.t_step = (c.t_last - c.t_first) / static_cast<double>(std::max<int64_t>(g.size[3] - 1, 1)) / 4;
        c.t = c.t_first;
        if (o.t) {
            if (!(*o.t >= c.t_first && *o.t <= c.t_last))
                throw std::invalid_argument("--t " + std::to_string(*o.t) + " is outside the time range, " + std::to_string(c.t_first) + " to " + std::to_string(c.t_last));
            c.t = *o.t;
        }
    }
    return c;
}

// GLFW's keys as the controls' (controls.hpp).
std::optional<Key> key_of(int key) {
    switch (key) {
        case GLFW_KEY_UP: return Key::iso_up;
        case GLFW_KEY_DOWN: return Key::iso_down;
        case GLFW_KEY_PAGE_UP: return Key::iso_up_more;
        case GLFW_KEY_PAGE_DOWN: return Key::iso_down_more;
        case GLFW_KEY_RIGHT: return Key::t_forward;
        case GLFW_KEY_LEFT: return Key::t_back;
        case GLFW_KEY_SPACE: return Key::play;
        case GLFW_KEY_S: return Key::screenshot;
        case GLFW_KEY_R: return Key::reset;
        case GLFW_KEY_H: return Key::overlay;
        case GLFW_KEY_Q:
        case GLFW_KEY_ESCAPE: return Key::quit;
        default: return std::nullopt;
    }
}

class Viewer {
public:
    Viewer(const ScalarField& field, const ViewOptions& o)
        : o_(o),
          script_(parse_script(o.script)),
          c_(initial_controls(field, o)),
          window_(o.headless ? std::nullopt : std::make_optional<Window>(o.width, o.height, "isohull view")),
          gpu_(window_ ? &*window_ : nullptr, o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION")),
          final_layout_(window_ ? vk::ImageLayout::ePresentSrcKHR : vk::ImageLayout::eTransferSrcOptimal),
          pass_(make_render_pass(gpu_.device, gpu_.format, final_layout_)),
          surface_pipeline_(surface_pipeline(gpu_.device, pass_)),
          volume_pipeline_(volume_pipeline(gpu_.device, pass_)),
          normals_(gpu_.device),
          frame_(frame_box(RenderOptions{.frame = grid_frame(field.shape, o.scale)}, {})),
          diagonal_(cell_diagonal(field.shape, o.scale)),
          size_(o.width, o.height),
          swapchain_(make_target(nullptr)),
          pool_(gpu_.device, vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer, gpu_.family)),
          commands_(gpu_.device, vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1)),
          acquired_(gpu_.device, vk::SemaphoreCreateInfo()),
          fence_(gpu_.device, vk::FenceCreateInfo()),
          sources_(field, o_, gpu_) {
        if (window_) {
            install_input();
            panel_ = std::make_unique<Panel>(*window_, gpu_, pass_, static_cast<uint32_t>(swapchain_.images.size()));
        }
        if (!o.quiet) std::fprintf(stderr, "isohull view: %s\n", sources_.description().c_str());
    }
    ~Viewer() {
        gpu_.device.waitIdle();
        panel_.reset();
    }

    void run();

private:
    void install_input();
    void step_script();
    void update();
    enum class Drawn { drawn, stale, not_drawn };
    Drawn draw_frame(bool screenshot, bool panel);
    void record(const vk::raii::CommandBuffer& cmd, uint32_t image, bool screenshot, bool panel);
    void write_screenshot(const std::string& path);
    std::string state_json() const;
    // What a frame shows, to tell a frame that would draw the last one again.
    std::vector<double> scene_state() const {
        std::vector<double> v = {c_.iso, c_.t, c_.camera.azimuth, c_.camera.elevation, c_.camera.distance, c_.pan.x, c_.pan.y, c_.density,
                                 double(c_.overlay), double(swapchain_.extent.width), double(swapchain_.extent.height)};
        v.insert(v.end(), c_.levels.begin(), c_.levels.end());
        v.insert(v.end(), c_.band_visible.begin(), c_.band_visible.end());
        return v;
    }
    Swapchain make_target(Swapchain* old);
    void remake_target();
    void write_screenshots(bool numbered);
    vk::Extent2D wanted_size() const { return window_ ? window_->framebuffer_size() : size_; }

    static Viewer& of(GLFWwindow* w) { return *static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

    ViewOptions o_;
    std::vector<Command> script_;
    size_t next_command_ = 0;
    int64_t wait_frames_ = 0;
    std::optional<vk::Extent2D> wait_size_;
    std::vector<std::string> screenshots_;  // the next frame's, from the script
    std::string capture_;                   // the script's `capture`: the next frame with the panel
    uint64_t numbered_ = 0;                 // key S's screenshots so far
    Controls c_;

    std::optional<Window> window_;  // none: headless
    Gpu gpu_;
    vk::ImageLayout final_layout_;  // the frame's image after the render pass: to present, or to copy out (headless)
    vk::raii::RenderPass pass_;
    Pipeline surface_pipeline_, volume_pipeline_;
    VertexNormals normals_;
    Box frame_;
    double diagonal_;
    vk::Extent2D size_;  // headless: the image's
    Swapchain swapchain_;
    vk::raii::CommandPool pool_;
    vk::raii::CommandBuffers commands_;
    vk::raii::Semaphore acquired_;
    vk::raii::Fence fence_;
    Buffer readback_;
    std::unique_ptr<Panel> panel_;

    Sources sources_;
    bool generate_ = false, sum_normals_ = false;  // this frame records the embedded generation, the normals
    Buffer cells_;                                  // volumes: sorted_cells of cells_key_
    uint64_t cells_count_ = 0;
    std::optional<std::tuple<glm::mat4, std::vector<char>, double>> cells_key_;

    uint64_t frames_ = 0;
    Clock::time_point started_ = Clock::now(), last_frame_ = Clock::now(), first_frame_;
    double frame_ms_ = 0;
    std::vector<double> drawn_state_;
    glm::dvec2 cursor_{0};
};

void Viewer::install_input() {
    GLFWwindow* w = window_->handle();
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, [](GLFWwindow* w, int key, int, int action, int) {
        Viewer& v = of(w);
        if (action == GLFW_RELEASE || (v.panel_ && v.panel_->wants_keyboard())) return;
        if (const auto k = key_of(key)) press(v.c_, *k);
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* w, double x, double y) {
        Viewer& v = of(w);
        const glm::dvec2 delta = glm::dvec2(x, y) - v.cursor_;
        v.cursor_ = glm::dvec2(x, y);
        if (v.panel_ && v.panel_->wants_mouse()) return;
        if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) orbit(v.c_, delta.x, delta.y);
        else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS || glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
            pan(v.c_, delta.x, delta.y, v.swapchain_.extent.height);
    });
    glfwSetScrollCallback(w, [](GLFWwindow* w, double, double dy) {
        Viewer& v = of(w);
        if (!(v.panel_ && v.panel_->wants_mouse())) zoom(v.c_, dy);
    });
}

// One command a frame, after the frames and the size it waits for.
void Viewer::step_script() {
    if (wait_frames_ > 0) {
        --wait_frames_;
        return;
    }
    if (wait_size_) {
        const vk::Extent2D now = swapchain_.extent;
        if (now.width != wait_size_->width || now.height != wait_size_->height) return;
        wait_size_.reset();
    }
    if (next_command_ >= script_.size()) return;
    const Command& cmd = script_[next_command_++];
    const std::string& v = cmd.verb;
    if (v == "iso") c_.iso = std::clamp(cmd.number(0), c_.iso_lo, c_.iso_hi);
    else if (v == "t") set_time(c_, cmd.number(0));
    else if (v == "key") press(c_, key_named(cmd.args[0]));
    else if (v == "drag") orbit(c_, cmd.number(0), cmd.number(1));
    else if (v == "pan") pan(c_, cmd.number(0), cmd.number(1), swapchain_.extent.height);
    else if (v == "scroll") zoom(c_, cmd.number(0));
    else if (v == "frames") wait_frames_ = static_cast<int64_t>(cmd.number(0));
    else if (v == "screenshot") screenshots_.push_back(cmd.args[0]);
    else if (v == "capture") capture_ = cmd.args[0];
    else if (v == "print") std::printf("%s\n", state_json().c_str()), std::fflush(stdout);
    else if (v == "close") c_.close = true;
    else if (v == "resize") {
        unsigned w = 0, h = 0;
        char x = 0;
        if (std::sscanf(cmd.args[0].c_str(), "%u%c%u", &w, &x, &h) != 3 || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192)
            throw std::invalid_argument("--script: resize " + cmd.args[0] + ": give WxH, 16 to 8192 each");
        if (window_) glfwSetWindowSize(window_->handle(), static_cast<int>(w), static_cast<int>(h));
        size_ = vk::Extent2D(w, h);
        wait_size_ = size_;
    }
}

std::string Viewer::state_json() const {
    char line[640];
    std::snprintf(line, sizeof line,
                  "{\"frame\":%llu,\"iso\":%.17g,\"t\":%.17g,\"playing\":%s,\"vertices\":%llu,\"simplices\":%llu,\"width\":%u,\"height\":%u,\"extractions\":%llu,"
                  "\"azimuth\":%.6g,\"elevation\":%.6g,\"distance\":%.6g,\"seconds\":%.6f}",
                  static_cast<unsigned long long>(frames_), c_.iso, c_.t, c_.playing ? "true" : "false", static_cast<unsigned long long>(sources_.vertices()),
                  static_cast<unsigned long long>(sources_.simplices()), swapchain_.extent.width, swapchain_.extent.height,
                  static_cast<unsigned long long>(sources_.extractions()), c_.camera.azimuth, c_.camera.elevation, c_.camera.distance,
                  frames_ ? seconds_since(first_frame_) : 0.0);
    return line;
}

// What the controls changed since the last frame: a new extraction, slice or volume order.
void Viewer::update() {
    const Sources::Change change = sources_.update(c_);
    generate_ = generate_ || change.generate;
    sum_normals_ = sum_normals_ || change.generate || change.uploaded;
    if (c_.levels.empty()) return;
    const View view = view_of(frame_, c_.camera, swapchain_.extent.width, swapchain_.extent.height, c_.pan);
    auto key = std::make_tuple(view.view_projection, c_.band_visible, c_.density);
    if (!change.uploaded && cells_key_ == key) return;
    std::vector<float> opacity(c_.band_visible.begin(), c_.band_visible.end());
    const std::vector<float> cells = sorted_cells(sources_.volume(), static_cast<int>(c_.levels.size()) - 1, view, c_.density, opacity);
    const vk::DeviceSize bytes = cells.size() * sizeof(float);
    if (cells_.bytes < bytes) cells_ = gpu_.host_buffer(bytes + bytes / 2, vk::BufferUsageFlagBits::eVertexBuffer);
    cells_.write(cells.data(), bytes);
    cells_count_ = cells.size() / 16;
    cells_key_ = std::move(key);
}

void Viewer::record(const vk::raii::CommandBuffer& cmd, uint32_t image, bool screenshot, bool panel) {
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    const MeshOnGpu& m = sources_.mesh();
    if (generate_) sources_.record_generation(cmd);
    if (sum_normals_ && c_.levels.empty()) normals_.record(cmd, *m.positions.buffer, *m.indices.buffer, *m.normals.buffer, m.vertices, m.triangles, diagonal_);
    generate_ = sum_normals_ = false;
    const vk::Extent2D e = swapchain_.extent;
    const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(kBackground), vk::ClearDepthStencilValue(1.0f, 0)};
    cmd.beginRenderPass(vk::RenderPassBeginInfo(*pass_, *swapchain_.framebuffers[image], vk::Rect2D({0, 0}, e), clear), vk::SubpassContents::eInline);
    set_viewport(cmd, e.width, e.height);
    const View view = view_of(frame_, c_.camera, e.width, e.height, c_.pan);
    if (c_.levels.empty() && m.triangles > 0) {
        cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *surface_pipeline_.pipeline);
        push_camera(cmd, surface_pipeline_, view);
        cmd.bindVertexBuffers(0, {*m.positions.buffer, *m.normals.buffer}, {vk::DeviceSize(0), vk::DeviceSize(0)});
        cmd.bindIndexBuffer(*m.indices.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(m.triangles * 3), 1, 0, 0, 0);
    } else if (!c_.levels.empty() && cells_count_ > 0) {
        cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *volume_pipeline_.pipeline);
        push_camera(cmd, volume_pipeline_, view);
        cmd.bindVertexBuffers(0, *cells_.buffer, vk::DeviceSize(0));
        cmd.draw(12, static_cast<uint32_t>(cells_count_), 0, 0);
    }
    if (panel) panel_->record(cmd);
    cmd.endRenderPass();
    if (screenshot) {
        // The image as drawn, before it is presented: to transfer, copied out, back to present.
        const vk::Image target = swapchain_.images[image];
        const vk::ImageSubresourceRange whole(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);
        const vk::DeviceSize bytes = vk::DeviceSize(e.width) * e.height * 4;
        if (readback_.bytes < bytes) readback_ = gpu_.host_buffer(bytes, vk::BufferUsageFlagBits::eTransferDst);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer, {}, nullptr, nullptr,
                            vk::ImageMemoryBarrier(vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead, final_layout_,
                                                   vk::ImageLayout::eTransferSrcOptimal, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, target, whole));
        cmd.copyImageToBuffer(target, vk::ImageLayout::eTransferSrcOptimal, *readback_.buffer,
                              vk::BufferImageCopy(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0}, {e.width, e.height, 1}));
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eBottomOfPipe | vk::PipelineStageFlagBits::eHost, {},
                            vk::MemoryBarrier(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead), nullptr,
                            vk::ImageMemoryBarrier(vk::AccessFlagBits::eTransferRead, {}, vk::ImageLayout::eTransferSrcOptimal, final_layout_,
                                                   VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, target, whole));
    }
    cmd.end();
}

// The screenshot's pixels as RGBA (the swapchain's may be BGRA), written as the offscreen
// renderer writes its images.
void Viewer::write_screenshot(const std::string& path) {
    const vk::Extent2D e = swapchain_.extent;
    RenderedImage image{e.width, e.height, std::vector<uint8_t>(size_t(e.width) * e.height * 4), 0};
    const auto* pixels = static_cast<const uint8_t*>(readback_.memory.mapMemory(0, VK_WHOLE_SIZE));
    std::memcpy(image.rgba.data(), pixels, image.rgba.size());
    readback_.memory.unmapMemory();
    const bool bgra = gpu_.format == vk::Format::eB8G8R8A8Unorm;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        if (bgra) std::swap(image.rgba[i], image.rgba[i + 2]);
        image.surface_pixels += image.rgba[i + 3] >= (c_.levels.empty() ? 255 : 1);
    }
    write_png(path, image);
    std::printf("{\"screenshot\":\"%s\",\"width\":%u,\"height\":%u,\"covered_pixels\":%llu,\"state\":%s}\n", path.c_str(), e.width, e.height,
                static_cast<unsigned long long>(image.surface_pixels), state_json().c_str());
    std::fflush(stdout);
}

// Draws, presents and waits for one frame. not_drawn: the swapchain no longer fits the window;
// stale: drawn (and copied for a screenshot), but the swapchain is to be remade.
Viewer::Drawn Viewer::draw_frame(bool screenshot, bool panel) {
    const auto& cmd = commands_[0];
    if (!window_) {  // headless: one image, nothing to acquire or present
        cmd.reset();
        record(cmd, 0, screenshot, panel);
        const vk::CommandBuffer handle = *cmd;
        gpu_.queue.submit(vk::SubmitInfo({}, {}, handle), *fence_);
        gpu_.wait(fence_, "a frame");
        gpu_.device.resetFences(*fence_);
        gpu_.vulkan.throw_on_messages();
        return Drawn::drawn;
    }
    vk::Result acquired = vk::Result::eSuccess;
    uint32_t image = 0;
    try {
        std::tie(acquired, image) = swapchain_.swapchain.acquireNextImage(uint64_t(300) * 1000000000, *acquired_, nullptr);
    } catch (const vk::OutOfDateKHRError&) {
        return Drawn::not_drawn;
    }
    if (acquired == vk::Result::eTimeout || acquired == vk::Result::eNotReady) throw std::runtime_error("the window gave no image to draw into in 300 s");
    cmd.reset();
    record(cmd, image, screenshot, panel);
    const vk::PipelineStageFlags wait_stage = vk::PipelineStageFlagBits::eColorAttachmentOutput;
    const vk::CommandBuffer handle = *cmd;
    const vk::Semaphore wait = *acquired_, signal = *swapchain_.rendered[image];
    gpu_.queue.submit(vk::SubmitInfo(wait, wait_stage, handle, signal), *fence_);
    gpu_.wait(fence_, "a frame");
    gpu_.device.resetFences(*fence_);
    vk::Result presented = vk::Result::eSuccess;
    try {
        presented = gpu_.queue.presentKHR(vk::PresentInfoKHR(signal, *swapchain_.swapchain, image));
    } catch (const vk::OutOfDateKHRError&) {
        presented = vk::Result::eErrorOutOfDateKHR;
    }
    gpu_.vulkan.throw_on_messages();
    return presented == vk::Result::eSuccess ? Drawn::drawn : Drawn::stale;
}

Swapchain Viewer::make_target(Swapchain* old) {
    if (window_) return make_swapchain(gpu_.physical, gpu_.device, gpu_.surface, gpu_.format, window_->framebuffer_size(), pass_, old);
    return make_offscreen_target(gpu_.physical, gpu_.device, gpu_.format, size_, pass_);
}

void Viewer::run() {
    while (!(window_ && glfwWindowShouldClose(window_->handle())) && !c_.close) {
        // Nothing moving and nothing scripted: sleep until the next event (a still window costs
        // nothing); else take the events there are and draw on.
        const bool still = next_command_ >= script_.size() && wait_frames_ == 0 && !c_.playing && drawn_state_ == scene_state();
        if (window_ && still) glfwWaitEventsTimeout(1.0);
        else if (window_) glfwPollEvents();
        const vk::Extent2D size = wanted_size();
        if (size.width == 0 || size.height == 0) {  // minimised
            glfwWaitEvents();
            continue;
        }
        if (size.width != swapchain_.extent.width || size.height != swapchain_.extent.height) remake_target();
        // Headless, the script is all the input: its end closes the viewer.
        if (!window_ && next_command_ >= script_.size() && wait_frames_ == 0 && !wait_size_) break;
        step_script();
        advance(c_, seconds_since(last_frame_));
        last_frame_ = Clock::now();
        update();
        if (panel_) panel_->build(c_, {sources_.description(), sources_.vertices(), sources_.simplices(), sources_.extract_ms(), frame_ms_});
        const bool numbered = c_.screenshot;
        const bool screenshot = numbered || !screenshots_.empty() || !capture_.empty();
        const bool panel = panel_ && c_.overlay && (!capture_.empty() || !(numbered || !screenshots_.empty()));
        const auto frame_started = Clock::now();
        const Drawn drawn = draw_frame(screenshot, panel);
        if (drawn != Drawn::drawn) {
            remake_target();
            if (drawn == Drawn::not_drawn) continue;  // the same frame again, screenshot and all
        }
        frame_ms_ = ms_since(frame_started);
        drawn_state_ = scene_state();
        if (frames_++ == 0) first_frame_ = Clock::now();
        write_screenshots(numbered);
    }
    gpu_.device.waitIdle();
    if (o_.stats) {
        const double seconds = seconds_since(started_);
        std::printf("{\"frames\":%llu,\"seconds\":%.3f,\"fps\":%.2f,\"extractions\":%llu,\"last_extract_ms\":%.3f,\"device\":\"%s\",\"final\":%s}\n",
                    static_cast<unsigned long long>(frames_), seconds, static_cast<double>(frames_) / seconds, static_cast<unsigned long long>(sources_.extractions()),
                    sources_.extract_ms(), gpu_.name.c_str(), state_json().c_str());
    }
}

void Viewer::remake_target() {
    gpu_.device.waitIdle();
    Swapchain old = std::move(swapchain_);
    swapchain_ = make_target(&old);
}

// The frame just drawn, copied out: key S's numbered file, the script's screenshots and capture.
void Viewer::write_screenshots(bool numbered) {
    if (numbered) {
        char name[32];
        std::snprintf(name, sizeof name, "%04llu.png", static_cast<unsigned long long>(++numbered_));
        write_screenshot(o_.screenshot_prefix + name);
        c_.screenshot = false;
    }
    for (const std::string& path : screenshots_) write_screenshot(path);
    screenshots_.clear();
    if (!capture_.empty()) write_screenshot(capture_), capture_.clear();
}

}  // namespace

void run_viewer(const ScalarField& field, const ViewOptions& options) {
    Viewer viewer(field, options);
    viewer.run();
}

}  // namespace isohull::view
