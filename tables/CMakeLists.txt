# The canonical table generator: polytopes, the exact placing hull, patches, the binary
# table format, lazy tables, and the built-in cube tables made by the generator at build time.
add_library(isohull_tables
  src/atomic_write.cpp
  src/polytope.cpp
  src/placing_hull.cpp
  src/patch.cpp
  src/table.cpp
)
target_include_directories(isohull_tables PUBLIC include PRIVATE src)
target_link_libraries(isohull_tables PUBLIC PkgConfig::GMPXX Threads::Threads PRIVATE ZLIB::ZLIB)

add_executable(isohull-tablegen tablegen.cpp)
target_link_libraries(isohull-tablegen PRIVATE isohull_tables)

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
add_library(isohull_builtin_tables src/builtin.cpp ${builtin_asm})
target_link_libraries(isohull_builtin_tables PUBLIC isohull_tables)
