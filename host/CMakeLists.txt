# host/: the C++ library's upper layers and the command-line tool.
add_subdirectory(cli)
