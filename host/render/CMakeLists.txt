# host/render: offscreen rendering of surfaces (isohull render), on its own Vulkan device. Built
# with the Vulkan backend where stb (PNG) and GLM (the camera) are there; not installed: the
# library's users bring their own renderer (the embedding API).
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(spirv_dir ${CMAKE_CURRENT_BINARY_DIR}/spirv)
file(MAKE_DIRECTORY ${spirv_dir})
set(shader_includes)
isohull_shader(render_surface_vert render_surface.vert)
isohull_shader(render_surface_frag render_surface.frag)
isohull_shader(render_volume_vert render_volume.vert)
isohull_shader(render_volume_frag render_volume.frag)
isohull_shader(render_normals_comp render_normals.comp)
add_library(isohull_render STATIC offscreen.cpp scene.cpp ${spirv_dir}/render_normals_comp.h ${spirv_dir}/render_surface_vert.h ${spirv_dir}/render_surface_frag.h ${spirv_dir}/render_volume_vert.h
                                  ${spirv_dir}/render_volume_frag.h)
# The viewer (host/view) draws through scene.hpp: it sees this folder and its SPIR-V.
target_include_directories(isohull_render PUBLIC ${public_include} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(isohull_render PUBLIC isohull_core Vulkan::Headers glm::glm PRIVATE PkgConfig::STB ${CMAKE_DL_LIBS})
