find_package(GTest)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "the tests need GoogleTest (Debian: libgtest-dev); or -DISOHULL_BUILD_TESTS=OFF")
endif()
if(NOT TARGET isohull_io OR NOT TARGET isohull)
  message(FATAL_ERROR "the tests need isohull::io and the command line (zlib, muparser, CLI11)")
endif()
include(GoogleTest)

add_library(isohull_test_checks STATIC tables/patch_checks.cpp)
target_link_libraries(isohull_test_checks PUBLIC isohull_tables)
# Tests of internals (the sign words) include their private headers from the source tree.
target_include_directories(isohull_test_checks PUBLIC ${PROJECT_SOURCE_DIR})

# Helpers the suites share (tests/support): fields, mesh equality and mesh validity.
add_library(isohull_test_support INTERFACE)
target_include_directories(isohull_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isohull_test_support INTERFACE isohull_core isohull_validate GTest::gtest)

function(isohull_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE isohull_test_checks GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

isohull_test(test_patches tables/test_patches.cpp)
isohull_test(test_tables tables/test_tables.cpp)
isohull_test(test_matching tables/test_matching.cpp)
isohull_test(test_symmetry tables/test_symmetry.cpp)
isohull_test(test_polytope tables/test_polytope.cpp)
add_subdirectory(cli)

if(ISOHULL_BUILD_BENCHMARKS)
  find_package(benchmark)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "the benchmarks need Google Benchmark (Debian: libbenchmark-dev); or -DISOHULL_BUILD_BENCHMARKS=OFF")
  endif()
  add_executable(isohull-bench-tables bench/bench_tables.cpp)
  target_link_libraries(isohull-bench-tables PRIVATE isohull_tables benchmark::benchmark)
  add_executable(isohull-bench-extract bench/bench_extract.cpp)
  target_link_libraries(isohull-bench-extract PRIVATE isohull_cpu isohull_io benchmark::benchmark)
  if(TARGET isohull_vulkan)
    target_link_libraries(isohull-bench-extract PRIVATE isohull_vulkan isohull_extractor)
  endif()
  add_executable(isohull-bench-writers bench/bench_writers.cpp)
  target_link_libraries(isohull-bench-writers PRIVATE isohull_cpu isohull_io)
  add_executable(isohull-bench-slice bench/bench_slice.cpp)
  target_link_libraries(isohull-bench-slice PRIVATE isohull_slice isohull_cpu benchmark::benchmark)
  if(TARGET isohull_vulkan)
    target_link_libraries(isohull-bench-slice PRIVATE isohull_vulkan)
  endif()
  # The §2.2 self-intersection experiment (tests/README.md): a program run by hand, not a test.
  add_executable(isohull-intersection-experiment bench/intersection_experiment.cpp)
  target_link_libraries(isohull-intersection-experiment PRIVATE isohull_cpu isohull_validate)
  # The direct construction against table lookup (tests/README.md): a program run by hand.
  add_executable(isohull-direct-experiment bench/direct_experiment.cpp)
  target_link_libraries(isohull-direct-experiment PRIVATE isohull_cpu isohull_validate)
  target_include_directories(isohull-direct-experiment PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/ridges.hpp
  set_target_properties(isohull-bench-tables isohull-bench-extract isohull-bench-slice isohull-bench-writers isohull-intersection-experiment isohull-direct-experiment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${ISOHULL_PROGRAM_DIR})
endif()

add_executable(test_cpu_extract cpu/test_extract.cpp cpu/test_layers.cpp cpu/test_sign_words.cpp cpu/test_piece_pool.cpp cpu/test_rectilinear.cpp cpu/test_slabs.cpp)
target_link_libraries(test_cpu_extract PRIVATE isohull_test_checks isohull_test_support isohull_cpu GTest::gtest_main)
gtest_discover_tests(test_cpu_extract DISCOVERY_TIMEOUT 60)

add_executable(test_validate validate/test_mesh_checks.cpp validate/test_intersections.cpp)
target_link_libraries(test_validate PRIVATE isohull_test_support isohull_cpu GTest::gtest_main)
gtest_discover_tests(test_validate DISCOVERY_TIMEOUT 60)

add_executable(test_slice slice/test_slice.cpp slice/test_mesh_file.cpp)
target_link_libraries(test_slice PRIVATE isohull_test_support isohull_slice isohull_cpu GTest::gtest_main)
gtest_discover_tests(test_slice DISCOVERY_TIMEOUT 60)

# Interval volumes; the Vulkan backend's bytes on whatever device there is (lavapipe in CI).
add_executable(test_interval interval/test_interval.cpp)
target_link_libraries(test_interval PRIVATE isohull_test_support isohull_interval isohull_cpu GTest::gtest_main)
gtest_discover_tests(test_interval DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
# The interval command's bytes as recorded before its speed work, for 1 and 3 threads (and on
# Vulkan, where built): a faster construction keeps the output.
if(TARGET isohull_vulkan)
  set(interval_checksums_vulkan vulkan)
endif()
add_test(NAME interval.output_checksums COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interval/interval_checksums.sh $<TARGET_FILE:isohull>
         ${CMAKE_CURRENT_BINARY_DIR}/interval_checksums ${interval_checksums_vulkan})
set_tests_properties(interval.output_checksums PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
add_executable(test_solid_slice interval/test_solid_slice.cpp)
target_link_libraries(test_solid_slice PRIVATE isohull_test_support isohull_interval isohull_io GTest::gtest_main)
gtest_discover_tests(test_solid_slice DISCOVERY_TIMEOUT 60)

add_executable(test_io io/test_io.cpp io/test_mesh_parts.cpp io/test_mapped_input.cpp io/test_time_series.cpp io/test_expression_sampler.cpp io/test_text_format.cpp)
target_link_libraries(test_io PRIVATE isohull_test_support isohull_cpu isohull_io GTest::gtest_main ZLIB::ZLIB PkgConfig::MUPARSER)
# The expression sampler's and the number formatting's tests include private headers of
# isohull::io from the source tree.
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)

# The NetCDF reader, on files the suite writes with libnetcdf (and the climate files of
# tests/data/fetch.sh when they are there).
add_executable(test_netcdf io/test_netcdf.cpp)
target_link_libraries(test_netcdf PRIVATE isohull_test_support isohull_cpu isohull_io isohull_slice PkgConfig::NETCDF GTest::gtest_main)
gtest_discover_tests(test_netcdf DISCOVERY_TIMEOUT 60)

# The Vulkan backend, on whatever device there is (lavapipe in CI), with validation on.
if(TARGET isohull_vulkan)
  add_executable(test_vulkan_extract vulkan/test_vulkan_extract.cpp)
  target_link_libraries(test_vulkan_extract PRIVATE isohull_test_support isohull_vulkan isohull_extractor isohull_cpu GTest::gtest_main)
  target_include_directories(test_vulkan_extract PRIVATE ${PROJECT_SOURCE_DIR})  # host/vulkan/context.hpp: the device choice
  gtest_discover_tests(test_vulkan_extract DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache;VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT")
  add_executable(test_vulkan_slice vulkan/test_vulkan_slice.cpp)
  target_link_libraries(test_vulkan_slice PRIVATE isohull_test_support isohull_vulkan isohull_slice isohull_cpu GTest::gtest_main)
  gtest_discover_tests(test_vulkan_slice DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache;VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT")
  add_executable(test_vulkan_embed vulkan/test_vulkan_embed.cpp)
  target_link_libraries(test_vulkan_embed PRIVATE isohull_test_support isohull_vulkan isohull_cpu Vulkan::Headers GTest::gtest_main ${CMAKE_DL_LIBS})
  gtest_discover_tests(test_vulkan_embed DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
endif()
if(TARGET isohull-render-offscreen)
  add_test(NAME vulkan.render_offscreen COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/check_render.sh $<TARGET_FILE:isohull-render-offscreen>
    ${CMAKE_CURRENT_BINARY_DIR}/render_offscreen.png)
  set_tests_properties(vulkan.render_offscreen PROPERTIES
    ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache;ISOHULL_VULKAN_VALIDATION=1")
endif()

# Another project using isohull: through the installed package (CPU-only, and with the Vulkan
# backend) and through add_subdirectory.
if(ISOHULL_INSTALL)
  set(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  add_test(NAME consumer.installed COMMAND ${consumer} ${CMAKE_CURRENT_BINARY_DIR}/consumer-installed installed)
  if(TARGET isohull_vulkan)
    add_test(NAME consumer.installed_vulkan COMMAND ${consumer} ${CMAKE_CURRENT_BINARY_DIR}/consumer-installed-vulkan installed-vulkan)
    set_tests_properties(consumer.installed_vulkan PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
  endif()
  find_program(MPIRUN mpirun)
  if(TARGET isohull_mpi AND MPIRUN)
    add_test(NAME consumer.installed_mpi COMMAND ${consumer} ${CMAKE_CURRENT_BINARY_DIR}/consumer-installed-mpi installed-mpi)
  endif()
  add_test(NAME consumer.subdirectory COMMAND ${consumer} ${CMAKE_CURRENT_BINARY_DIR}/consumer-subdirectory subdirectory)
endif()

# The Python module's tests (pytest), with the build tree's package on PYTHONPATH.
if(TARGET isohull_python)
  add_subdirectory(python)
endif()

# The direct construction (the paper's basic algorithm, extract --direct) against table lookup.
add_executable(test_direct direct/test_direct.cpp)
target_link_libraries(test_direct PRIVATE isohull_test_support isohull_extractor isohull_cpu isohull_validate GTest::gtest_main)
gtest_discover_tests(test_direct DISCOVERY_TIMEOUT 60)
