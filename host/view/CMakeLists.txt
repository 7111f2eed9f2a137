# host/view: the interactive viewer (isohull view), GLFW for the window and Dear ImGui for the
# panel. A target of its own, not installed: the library never depends on either.
add_library(isohull_view STATIC viewer.cpp window.cpp gpu.cpp sources.cpp panel.cpp controls.cpp)
target_include_directories(isohull_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Dear ImGui's Vulkan backend calls the loader's exports (Vulkan::Vulkan); the rest of isohull
# loads it at run time.
target_link_libraries(isohull_view PUBLIC isohull_render isohull_extractor isohull_interval isohull_vulkan PRIVATE glfw PkgConfig::IMGUI Vulkan::Vulkan)
