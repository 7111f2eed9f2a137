cmake_minimum_required(VERSION 3.25)
project(isohull VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ISOHULL_BUILD_TESTS "Build the tests" ON)
option(ISOHULL_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
find_package(CLI11 CONFIG REQUIRED)
# The Vulkan backend needs the Vulkan headers and glslangValidator (Debian: libvulkan-dev,
# glslang-tools); without them isohull builds CPU-only. Found here so that the tests see the
# imported targets too.
option(ISOHULL_REQUIRE_VULKAN "Fail the configuration when the Vulkan backend cannot be built" OFF)
find_package(Vulkan COMPONENTS glslangValidator)

# Aggregates with default members are initialized partially on purpose.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

add_subdirectory(tables)
add_subdirectory(host)

if(ISOHULL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
