# A project that uses isohull the way another project would: through the installed package
# (find_package, the default) or as a subdirectory (-DISOHULL_SOURCE_DIR=...). CI builds it both
# ways, CPU-only and with the Vulkan backend (-DCONSUMER_VULKAN=ON), and runs it.
cmake_minimum_required(VERSION 3.25)
project(isohull_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

option(CONSUMER_VULKAN "Also check isohull::vulkan" OFF)
set(ISOHULL_SOURCE_DIR "" CACHE PATH "Use isohull through add_subdirectory from this source tree instead of find_package")

if(ISOHULL_SOURCE_DIR)
  set(ISOHULL_BUILD_CLI OFF)
  set(ISOHULL_BUILD_VULKAN ${CONSUMER_VULKAN})
  set(ISOHULL_REQUIRE_VULKAN ${CONSUMER_VULKAN})
  add_subdirectory(${ISOHULL_SOURCE_DIR} isohull)
else()
  if(CONSUMER_VULKAN)
    find_package(isohull 0.1 REQUIRED COMPONENTS vulkan)
  else()
    find_package(isohull 0.1 REQUIRED)
  endif()
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE isohull::extractor isohull::interval isohull::validate isohull::tables)
if(CONSUMER_VULKAN)
  target_link_libraries(consumer PRIVATE isohull::vulkan)
  target_compile_definitions(consumer PRIVATE CONSUMER_VULKAN=1)
endif()
