// Offscreen rendering of a 3D surface with Vulkan: no window and no X server, so it runs on
// lavapipe in CI as on a GPU (`isohull render`). Its own instance and device, apart from the
// extractor's: the renderer needs a graphics queue, the extractor a compute one, and either
// can be had without the other.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

// Where the camera looks from: about the centre of the mesh's bounding box, z up, azimuth from
// +x towards +y and elevation above the xy plane (degrees), `distance` in radii of the
// bounding sphere; a perspective of `fov` degrees (vertical).
struct Camera {
    double azimuth = 35, elevation = 25, distance = 2.8, fov = 35;
};

struct RenderOptions {
    uint32_t width = 800, height = 600;  // 16 to 8192 each
    Camera camera;
    std::string device;       // name substring or index, as VulkanOptions::device; empty: the first
    bool validation = false;  // the Khronos layer with synchronization validation (also with ISOHULL_VULKAN_VALIDATION=1); a message fails the render
    // The box the camera frames, {lo x, y, z, hi x, y, z}; none: the mesh's bounding box. The
    // viewer frames the grid's box, which stays put while the isovalue changes.
    std::optional<std::array<double, 6>> frame;
    // Surfaces: an upper bound of the triangles' edges, the unit of the normals' fixed-point
    // weights (the grid cell's diagonal; 0: the mesh's longest edge). The viewer gives the
    // cell's, so that both draw the same normals.
    double cell_diagonal = 0;
};

// RGBA, 8 bits a channel, rows from the top.
struct RenderedImage {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;
    uint64_t surface_pixels = 0;  // pixels the surface covers
};

// The mesh (3D triangles) lit by a headlight, shaded by per-vertex normals (the triangles'
// area-weighted normals, summed on the GPU; both sides lit alike) on a dark background. Throws
// std::invalid_argument for a mesh that is not 3D or bad options, std::runtime_error for
// Vulkan (no device, validation messages).
RenderedImage render_mesh(const Mesh& mesh, const RenderOptions& options = {});

// How a volume is drawn: each band a colour of one ramp (blue, green, yellow, red over the
// bands), and light through `density` bounding radii of it dimmed by e^-1 (emission and
// absorption in each cell, integrated along each pixel's ray).
struct VolumeStyle {
    double density = 4;
};

// A 3D interval volume (tetrahedra, bands 0 .. bands-1) as a volume: its cells sorted back to
// front by the distance of their centroids, each integrating the pixel's ray through it, over
// a dark background. surface_pixels counts the pixels it touches at all. Throws as render_mesh.
RenderedImage render_volume(const SolidMesh& mesh, int bands, const VolumeStyle& style, const RenderOptions& options = {});

// --scale: each axis's coordinates of 3D points (3 floats a point) multiplied by its factor.
void scale_positions(std::span<float> positions, const std::array<float, 3>& scale);

// The first three axes of a grid as the renderers see them, each axis's coordinates multiplied
// by its scale: the box of its vertices (RenderOptions::frame) and its cells' longest diagonal
// (RenderOptions::cell_diagonal).
std::array<double, 6> grid_frame(const GridShape& grid, const std::array<float, 3>& scale = {1, 1, 1});
double cell_diagonal(const GridShape& grid, const std::array<float, 3>& scale = {1, 1, 1});

// The image as a PNG (RGB), written to a temporary name and renamed.
void write_png(const std::string& path, const RenderedImage& image);

}  // namespace isohull
