# host/vulkan: the Vulkan compute backend. Shaders (shaders/*.comp) are compiled to SPIR-V by
# glslangValidator at build time and embedded as C arrays; the Vulkan loader is opened at run
# time (Vulkan-Hpp's dynamic loader), so the tool still runs, on the CPU, where there is none.
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(spirv_dir ${CMAKE_CURRENT_BINARY_DIR}/spirv)
file(MAKE_DIRECTORY ${spirv_dir})
file(GLOB shader_includes ${shader_dir}/*.glsl)
set(spirv_headers)
function(isohull_shader name source)
  set(out ${spirv_dir}/${name}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2 ${ARGN} --vn spirv_${name} -o ${out} ${shader_dir}/${source}
    DEPENDS ${shader_dir}/${source} ${shader_includes}
    COMMENT "Compiling ${source} (${name}) to SPIR-V")
  set(spirv_headers ${spirv_headers} ${out} PARENT_SCOPE)
endfunction()
foreach(s busy_rows compact_cells compact_rows count_edges_and_simplices dispatch_args lookup_cells scan_add64 scan_local32 scan_local64
          summarize_rows write_simplices slice_count slice_weld slice_mark slice_write slice_place)
  isohull_shader(${s} ${s}.comp)
endforeach()
isohull_shader(count_edges_and_simplices_lazy count_edges_and_simplices.comp -DLAZY)
isohull_shader(count_edges_and_simplices_busy count_edges_and_simplices.comp -DBUSY_ROWS)
isohull_shader(count_edges_and_simplices_lazy_busy count_edges_and_simplices.comp -DLAZY -DBUSY_ROWS)
isohull_shader(compact_cells_busy compact_cells.comp -DBUSY_ROWS)
foreach(t 0 1 2 3 4 5 6 7)  # isohull::ScalarType
  isohull_shader(classify_vertices_${t} classify_vertices.comp -DTYPE=${t})
  isohull_shader(classify_vertices_ballot_${t} classify_vertices.comp -DTYPE=${t} -DBALLOT)
  isohull_shader(place_vertices_${t} place_vertices.comp -DTYPE=${t})
  isohull_shader(place_vertices_busy_${t} place_vertices.comp -DTYPE=${t} -DBUSY_ROWS)
endforeach()
add_custom_target(isohull_spirv DEPENDS ${spirv_headers})

isohull_library(vulkan buffers.cpp context.cpp embed.cpp engine.cpp extract_vulkan.cpp kernels.cpp passes.cpp slabs.cpp slice_passes.cpp slice_vulkan.cpp table_upload.cpp)
add_dependencies(isohull_vulkan isohull_spirv)
target_include_directories(isohull_vulkan PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(isohull_vulkan PUBLIC isohull_core isohull_slice PRIVATE Vulkan::Headers ${CMAKE_DL_LIBS})
target_compile_definitions(isohull_vulkan PUBLIC ISOHULL_HAVE_VULKAN=1)
set(ISOHULL_EXPORTED_TARGETS ${ISOHULL_EXPORTED_TARGETS} PARENT_SCOPE)
