# The Python module: the package isohull/ (__init__.py, pure Python) around the compiled
# extension isohull._isohull (pybind11). Both land in ${PROJECT_BINARY_DIR}/python/isohull,
# so PYTHONPATH=build/python imports the build tree without installing.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # after Python: pybind11 then uses FindPython's interpreter
if(NOT TARGET isohull_io)
  message(FATAL_ERROR "the Python module needs isohull::io (zlib, muparser); or -DISOHULL_BUILD_PYTHON=OFF")
endif()

set(ISOHULL_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "where the build tree's isohull package lives")
set(package_dir ${ISOHULL_PYTHON_DIR}/isohull)

pybind11_add_module(isohull_python MODULE module.cpp arrays.cpp extract.cpp interval.cpp marching_cubes.cpp tables.cpp)
set_target_properties(isohull_python PROPERTIES OUTPUT_NAME _isohull LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(isohull_python PRIVATE isohull_extractor isohull_interval isohull_cpu isohull_io isohull_validate isohull_tables)

# A build step of its own, so that editing __init__.py needs no relink.
add_custom_command(OUTPUT ${package_dir}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/isohull/__init__.py ${package_dir}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/isohull/__init__.py)
add_custom_target(isohull_python_package ALL DEPENDS ${package_dir}/__init__.py)
add_dependencies(isohull_python isohull_python_package)

if(ISOHULL_INSTALL)
  # Debian's python3 looks in lib/python3/dist-packages under the prefix; elsewhere pass
  # e.g. -DISOHULL_PYTHON_INSTALL_DIR=${Python_SITEARCH}.
  set(ISOHULL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "where 'cmake --install' puts the isohull package (relative: under the prefix)")
  install(TARGETS isohull_python LIBRARY DESTINATION ${ISOHULL_PYTHON_INSTALL_DIR}/isohull COMPONENT python)
  install(FILES isohull/__init__.py DESTINATION ${ISOHULL_PYTHON_INSTALL_DIR}/isohull COMPONENT python)
endif()
