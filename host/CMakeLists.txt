# host/: the library above the tables, one target a layer, public headers in include/isohull/:
#   isohull::core       grid, field and mesh types, extraction options, the cell-table choice and
#                       the labeling threshold shared by every backend
#   isohull::validate   mesh checks against the paper's theorems
#   isohull::cpu        the CPU extractor (the reference) and vertex normals
#   isohull::vulkan     the Vulkan compute extractor and the embedding API (when found)
#   isohull::extractor  the backend chosen at run time (cpu, vulkan, auto)
#   isohull::io         volume readers and mesh writers (needs zlib, libdeflate, muparser and libnetcdf)
#   isohull::slice      slices of a mesh by a hyperplane, time layers, the sliceable mesh file
#   isohull::interval   interval volumes: bands between levels as one d-simplicial mesh
# and the programs on top: the command line, the examples, the Python module.
set(public_include $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set(ISOHULL_EXPORTED_TARGETS isohull_tables)

function(isohull_library name)
  add_library(isohull_${name} ${ARGN})
  add_library(isohull::${name} ALIAS isohull_${name})
  set_target_properties(isohull_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(isohull_${name} PUBLIC ${public_include})
  set(ISOHULL_EXPORTED_TARGETS ${ISOHULL_EXPORTED_TARGETS} isohull_${name} PARENT_SCOPE)
endfunction()

isohull_library(core core/grid.cpp core/axis_coordinates.cpp core/memory_budget.cpp core/slabs.cpp)
target_link_libraries(isohull_core PUBLIC isohull_tables)

isohull_library(validate validate/mesh_checks.cpp validate/solid_checks.cpp validate/intersections.cpp)
target_link_libraries(isohull_validate PUBLIC isohull_core)

isohull_library(cpu cpu/extract.cpp cpu/direct.cpp cpu/normals.cpp cpu/slabs.cpp)
target_link_libraries(isohull_cpu PUBLIC isohull_core)

isohull_library(slice slice/hyperplane.cpp slice/edge_map.cpp slice/cut_cases.cpp slice/layer_index.cpp slice/slicer.cpp slice/weld.cpp slice/slice.cpp slice/mesh_file.cpp)
target_link_libraries(isohull_slice PUBLIC isohull_core)
# The slice's positions are the Vulkan slicer's bit for bit (shaders/slice_place.comp): each
# product and sum rounded on its own, where the target has fused multiply-add.
set_source_files_properties(slice/slicer.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

# The Vulkan backend needs the Vulkan headers and glslangValidator (Debian: libvulkan-dev,
# glslang-tools); without them isohull builds CPU-only.
if(ISOHULL_BUILD_VULKAN)
  find_package(Vulkan COMPONENTS glslangValidator GLOBAL)  # GLOBAL: the tests use its targets too
endif()
if(Vulkan_FOUND AND TARGET Vulkan::glslangValidator)
  add_subdirectory(vulkan)
elseif(ISOHULL_REQUIRE_VULKAN)
  message(FATAL_ERROR "Vulkan headers or glslangValidator not found (Debian: libvulkan-dev glslang-tools)")
elseif(ISOHULL_BUILD_VULKAN)
  message(WARNING "Vulkan headers or glslangValidator not found: building without the Vulkan backend")
endif()

isohull_library(extractor extractor/extractor.cpp extractor/layer_signs.cpp extractor/mesh_slicer.cpp)
target_link_libraries(isohull_extractor PUBLIC isohull_cpu isohull_slice)
if(TARGET isohull_vulkan)
  target_link_libraries(isohull_extractor PRIVATE isohull_vulkan)
endif()

# Extraction across an MPI job's ranks: where MPI is (Debian: libopenmpi-dev).
if(ISOHULL_BUILD_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    add_subdirectory(mpi)
  else()
    message(STATUS "MPI not found (Debian: libopenmpi-dev): building without isohull::mpi")
  endif()
endif()

isohull_library(interval interval/interval_volume.cpp interval/interval_slab.cpp interval/solid_slice.cpp)
target_link_libraries(isohull_interval PUBLIC isohull_extractor)

find_package(ZLIB GLOBAL)
pkg_check_modules(MUPARSER IMPORTED_TARGET GLOBAL muparser)
pkg_check_modules(LIBDEFLATE IMPORTED_TARGET GLOBAL libdeflate)
pkg_check_modules(NETCDF IMPORTED_TARGET GLOBAL netcdf)  # GLOBAL: the tests write NetCDF files too
if(ZLIB_FOUND AND MUPARSER_FOUND AND LIBDEFLATE_FOUND AND NETCDF_FOUND)
  isohull_library(io io/volume.cpp io/volume_data.cpp io/axis_coordinates.cpp io/time_series.cpp io/io_support.cpp io/read_samples.cpp io/gzip.cpp
                  io/nrrd.cpp io/npy.cpp io/raw.cpp io/netcdf.cpp io/netcdf_classic.cpp io/expression.cpp io/expression_tree.cpp
                  io/expression_plan.cpp io/expression_columns.cpp io/expression_sampler.cpp io/mesh_writers.cpp)
  target_link_libraries(isohull_io PUBLIC isohull_core PRIVATE ZLIB::ZLIB PkgConfig::MUPARSER PkgConfig::LIBDEFLATE PkgConfig::NETCDF)
  # a*b+c rounded twice, as muparser does: no fused multiply-add where the target has one.
  set_source_files_properties(io/expression_columns.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
  # Debian's muparser evaluates in bulk with OpenMP; the expression sampler limits it to one
  # thread per sampling thread (io/expression_sampler.cpp).
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(isohull_io PRIVATE OpenMP::OpenMP_CXX)
    target_compile_definitions(isohull_io PRIVATE ISOHULL_IO_OPENMP)
  endif()
else()
  message(WARNING "zlib, muparser, libdeflate or libnetcdf not found (Debian: zlib1g-dev libmuparser-dev libdeflate-dev libnetcdf-dev): "
                  "building without isohull::io")
endif()

set(ISOHULL_EXPORTED_TARGETS ${ISOHULL_EXPORTED_TARGETS} PARENT_SCOPE)

# Offscreen rendering (isohull render): with Vulkan, stb and GLM.
if(TARGET isohull_vulkan)
  pkg_check_modules(STB IMPORTED_TARGET GLOBAL stb)
  find_package(glm CONFIG QUIET)
  if(STB_FOUND AND glm_FOUND)
    add_subdirectory(render)
  else()
    message(WARNING "stb (libstb-dev) or GLM (libglm-dev) not found: building without isohull render")
  endif()
endif()
# The viewer (isohull view): the renderer in a window, with GLFW and Dear ImGui.
if(TARGET isohull_render AND TARGET isohull_interval)
  find_package(glfw3 CONFIG QUIET)
  pkg_check_modules(IMGUI IMPORTED_TARGET GLOBAL imgui)
  if(glfw3_FOUND AND IMGUI_FOUND)
    add_subdirectory(view)
  else()
    message(WARNING "GLFW (libglfw3-dev) or Dear ImGui (libimgui-dev) not found: building without isohull view")
  endif()
endif()

if(ISOHULL_BUILD_CLI)
  if(NOT TARGET isohull_io)
    message(FATAL_ERROR "the command line needs isohull::io (zlib, muparser, libdeflate, libnetcdf); or -DISOHULL_BUILD_CLI=OFF")
  endif()
  add_subdirectory(cli)
endif()
if(TARGET isohull_vulkan)
  add_subdirectory(examples)
endif()
if(ISOHULL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ISOHULL_INSTALL)
  add_subdirectory(cmake)
endif()
