add_executable(isohull main.cpp table_command.cpp)
target_link_libraries(isohull PRIVATE isohull_tables CLI11::CLI11)
# The binary lands at the top of the build tree: build/isohull.
set_target_properties(isohull PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
