# libFuzzer targets, one source a target (README.md here). Configured from the top level with
# -DISOHULL_BUILD_FUZZERS=ON and clang, which instruments the whole build.
if(NOT TARGET isohull_io)
  message(FATAL_ERROR "the fuzz targets need isohull::io (zlib, muparser, libdeflate, libnetcdf)")
endif()
set(isohull_fuzzers nrrd npy table expression netcdf polytope)
foreach(name ${isohull_fuzzers})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE isohull_io isohull_tables)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
# The expression target compares the sampler (an internal header) with muparser itself; the
# polytope target checks patches with the tests' independent checker.
target_include_directories(fuzz_expression PRIVATE ${PROJECT_SOURCE_DIR}/host/io)
target_link_libraries(fuzz_expression PRIVATE PkgConfig::MUPARSER)
target_sources(fuzz_polytope PRIVATE ${PROJECT_SOURCE_DIR}/tests/tables/patch_checks.cpp)
target_link_libraries(fuzz_table PRIVATE ZLIB::ZLIB)
list(TRANSFORM isohull_fuzzers PREPEND fuzz_ OUTPUT_VARIABLE isohull_fuzz_targets)
add_custom_target(fuzzers DEPENDS ${isohull_fuzz_targets})
