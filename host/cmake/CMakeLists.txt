# The installed package: headers as <isohull/...>, the libraries, and isohullConfig.cmake, so
# that another project says find_package(isohull) and links isohull::cpu, isohull::vulkan, ...
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/tables/include/isohull DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(host_include ${PROJECT_SOURCE_DIR}/host/include/isohull)
install(FILES ${host_include}/extractor.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull)
install(DIRECTORY ${host_include}/core ${host_include}/cpu ${host_include}/validate ${host_include}/slice ${host_include}/interval DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull)
# The Vulkan options are plain data that isohull/extractor.hpp needs in every build.
install(FILES ${host_include}/vulkan/options.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull/vulkan)
set(ISOHULL_PACKAGE_HAS_VULKAN OFF)
set(ISOHULL_PACKAGE_HAS_IO OFF)
set(ISOHULL_PACKAGE_IO_OPENMP OFF)
if(TARGET isohull_vulkan)
  install(FILES ${host_include}/vulkan/extract_vulkan.hpp ${host_include}/vulkan/embed.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull/vulkan)
  set(ISOHULL_PACKAGE_HAS_VULKAN ON)
endif()
if(TARGET isohull_io)
  install(DIRECTORY ${host_include}/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull)
  set(ISOHULL_PACKAGE_HAS_IO ON)
  set(ISOHULL_PACKAGE_IO_OPENMP ${OpenMP_CXX_FOUND})
endif()

set(ISOHULL_PACKAGE_HAS_MPI OFF)
if(TARGET isohull_mpi)
  install(DIRECTORY ${host_include}/mpi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isohull)
  set(ISOHULL_PACKAGE_HAS_MPI ON)
endif()

install(TARGETS ${ISOHULL_EXPORTED_TARGETS} EXPORT isohullTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/isohull)
install(EXPORT isohullTargets NAMESPACE isohull:: DESTINATION ${config_dir})
configure_package_config_file(isohullConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/isohullConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isohullConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isohullConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/isohullConfigVersion.cmake DESTINATION ${config_dir})
