# host/: the library above the tables (core grid and mesh types, the CPU extractor, mesh
# validation) and the command-line tool.
add_library(isohull_host
  core/grid.cpp
  cpu/extract.cpp
  cpu/normals.cpp
  validate/mesh_checks.cpp
  io/volume.cpp
  io/mesh_writers.cpp
)
target_include_directories(isohull_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(isohull_host PUBLIC isohull_builtin_tables Threads::Threads PRIVATE ZLIB::ZLIB PkgConfig::MUPARSER)

# The Vulkan backend (found in the top-level CMakeLists.txt).
if(Vulkan_FOUND AND TARGET Vulkan::glslangValidator)
  add_subdirectory(vulkan)
  add_subdirectory(examples)
elseif(ISOHULL_REQUIRE_VULKAN)
  message(FATAL_ERROR "Vulkan headers or glslangValidator not found (Debian: libvulkan-dev glslang-tools)")
else()
  message(WARNING "Vulkan headers or glslangValidator not found: building without the Vulkan backend")
endif()

add_subdirectory(cli)
