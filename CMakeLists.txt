cmake_minimum_required(VERSION 3.25)
project(isohull VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Isosurfaces in any dimension from canonical convex-hull tables, on the CPU and with Vulkan compute")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The library alone (tables, core, cpu) needs a C++20 compiler, CMake and GMP; everything else
# is optional. Tests and benchmarks are on by default only when isohull is the top-level project.
option(ISOHULL_BUILD_TESTS "Build the tests (GoogleTest)" ${PROJECT_IS_TOP_LEVEL})
option(ISOHULL_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(ISOHULL_BUILD_CLI "Build the isohull command line (CLI11)" ON)
option(ISOHULL_BUILD_PYTHON "Build the Python module (pybind11, numpy)" OFF)
option(ISOHULL_BUILD_VULKAN "Build the Vulkan backend when the Vulkan headers and glslangValidator are found" ON)
option(ISOHULL_BUILD_MPI "Build isohull::mpi and mpirun -n P isohull extract where MPI is found" ON)
option(ISOHULL_REQUIRE_VULKAN "Fail the configuration when the Vulkan backend cannot be built" OFF)
option(ISOHULL_INSTALL "Generate the install rules and the CMake package" ${PROJECT_IS_TOP_LEVEL})
# libFuzzer targets (tests/fuzz/README.md): clang only; the whole build is instrumented
# (coverage, ASan, UBSan), so use a build directory of its own.
option(ISOHULL_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang; instruments everything)" OFF)

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)

# Aggregates with default members are initialized partially on purpose.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

# Where the top-level project puts its programs: build/isohull, build/isohull-bench-extract, ...
if(PROJECT_IS_TOP_LEVEL)
  set(ISOHULL_PROGRAM_DIR ${PROJECT_BINARY_DIR})
else()
  set(ISOHULL_PROGRAM_DIR ${CMAKE_CURRENT_BINARY_DIR}/bin)
endif()

if(ISOHULL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ISOHULL_BUILD_FUZZERS needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(tables)
add_subdirectory(host)

if(ISOHULL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISOHULL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
