add_executable(isohull main.cpp extract_command.cpp table_command.cpp)
target_link_libraries(isohull PRIVATE isohull_host CLI11::CLI11)
if(TARGET isohull_vulkan)
  target_link_libraries(isohull PRIVATE isohull_vulkan)
endif()
# The binary lands at the top of the build tree: build/isohull.
set_target_properties(isohull PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
