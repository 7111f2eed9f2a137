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
add_library(isohull_render STATIC offscreen.cpp ${spirv_dir}/render_surface_vert.h ${spirv_dir}/render_surface_frag.h ${spirv_dir}/render_volume_vert.h
                                  ${spirv_dir}/render_volume_frag.h)
target_include_directories(isohull_render PUBLIC ${public_include} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(isohull_render PUBLIC isohull_core PRIVATE Vulkan::Headers PkgConfig::STB glm::glm ${CMAKE_DL_LIBS})
