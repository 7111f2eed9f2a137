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

add_subdirectory(cli)
