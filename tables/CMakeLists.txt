# isohull::tables — the canonical table generator (polytopes, the exact placing hull, patches),
# the binary table format, lazy tables, the built-in cube tables made by the generator at build
# time, and the support code every layer shares (thread pool, atomic file writes).
set(generator_sources
  src/support/atomic_write.cpp
  src/polytope.cpp
  src/placing_hull.cpp
  src/patch.cpp
  src/table_format.cpp
  src/table_build.cpp
  src/lazy_table.cpp
)
# Compiled once, linked into the table generator program and into the library.
add_library(isohull_table_generator OBJECT ${generator_sources})
target_include_directories(isohull_table_generator PUBLIC include PRIVATE src)
target_link_libraries(isohull_table_generator PUBLIC PkgConfig::GMPXX Threads::Threads)

add_executable(isohull-tablegen tablegen.cpp)
target_link_libraries(isohull-tablegen PRIVATE isohull_table_generator)

# Built-in cube tables (dimensions 1 to 4, default and pure hull), generated here and linked
# into the library image with .incbin: never edited or downloaded.
set(builtin_tables)
foreach(dim 1 2 3 4)
  foreach(variant default pure)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/cube${dim}-${variant}.ihtb)
    set(flag)
    if(variant STREQUAL pure)
      set(flag --pure-hull)
    endif()
    add_custom_command(OUTPUT ${out}
      COMMAND isohull-tablegen ${dim} ${out} ${flag}
      DEPENDS isohull-tablegen
      COMMENT "Generating the ${variant} cube ${dim} table")
    list(APPEND builtin_tables ${out})
  endforeach()
endforeach()
set(builtin_asm ${CMAKE_CURRENT_BINARY_DIR}/builtin_tables.S)
configure_file(src/builtin_tables.S.in ${builtin_asm} @ONLY)
set_source_files_properties(${builtin_asm} PROPERTIES OBJECT_DEPENDS "${builtin_tables}" LANGUAGE ASM)
enable_language(ASM)

# direct_patch.cpp (the paper's basic algorithm per cell, no table) is the library's alone.
add_library(isohull_tables $<TARGET_OBJECTS:isohull_table_generator> src/builtin.cpp src/direct_patch.cpp ${builtin_asm})
add_library(isohull::tables ALIAS isohull_tables)
set_target_properties(isohull_tables PROPERTIES EXPORT_NAME tables)
target_compile_features(isohull_tables PUBLIC cxx_std_20)
target_include_directories(isohull_tables PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(isohull_tables PRIVATE src)
target_link_libraries(isohull_tables PUBLIC PkgConfig::GMPXX Threads::Threads)
