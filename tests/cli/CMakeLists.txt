# Command-line behaviour: outputs, and a one-line error with a non-zero exit for bad input.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(cli $<TARGET_FILE:isohull>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})

function(cli_test name rc pattern)
  add_test(NAME cli.${name} COMMAND ${expect} ${rc} ${pattern} ${ARGN})
endfunction()

cli_test(help 0 "table-info" -- ${cli} --help)
cli_test(table_help 0 "--pure-hull" -- ${cli} table --help)
cli_test(cube4_stats 0 "\"simplices_total\":856864,\"max_simplices\":26" -- ${cli} table cube 4 --stats --quiet)
cli_test(cube4_pure 0 "\"simplices_total\":856960" -- ${cli} table cube 4 --stats --pure-hull --threads 2 --quiet)
cli_test(cube3_pure 0 "\"simplices_total\":836,\"max_simplices\":6" -- ${cli} table cube 3 --stats --pure-hull)
cli_test(simplex10 0 "\"entries\":2048" -- ${cli} table simplex 10 --stats --threads 2 --quiet)
cli_test(custom 0 "\"vertices\":5,\"edges\":5" -- ${cli} table custom 2 --vertices "0,0\;4,0\;4,2\;0,2\;2,3" --stats)
cli_test(sample 0 "seconds_per_entry" -- ${cli} table cube 5 --stats --sample 20 --quiet)
cli_test(save 0 "\"entries\":256" -- ${cli} table cube 3 --out ${work}/cube3.ihtb --stats)
add_test(NAME cli.info COMMAND ${expect} 0 "\"simplices_total\":820" -- ${cli} table-info ${work}/cube3.ihtb)
set_tests_properties(cli.info PROPERTIES DEPENDS cli.save)
add_test(NAME cli.json COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_json.sh ${cli} ${work}/json)

cli_test(unknown_polytope 1 "unknown polytope 'sphere'" --one-line -- ${cli} table sphere 3)
cli_test(dim_zero 1 "dimension 0 out of range" --one-line -- ${cli} table cube 0)
cli_test(dim_large 1 "out of range" --one-line -- ${cli} table simplex 40)
cli_test(dim_not_number 2 "DIM" --one-line -- ${cli} table cube three)
cli_test(no_subcommand 2 "subcommand" --one-line -- ${cli})
cli_test(too_many 1 "too many to tabulate" --one-line -- ${cli} table cube 5 --stats)
cli_test(bad_entry 1 "not a decimal labeling" --one-line -- ${cli} table cube 3 --entries 12x --stats)
cli_test(entry_too_big 1 "needs more than" --one-line -- ${cli} table cube 3 --entries 256 --stats)
cli_test(custom_degenerate 1 "do not span" --one-line -- ${cli} table custom 2 --vertices "0,0\;1,1\;2,2")
cli_test(out_with_sample 1 "--out writes a full table" --one-line -- ${cli} table cube 5 --sample 3 --out ${work}/x.ihtb)
cli_test(missing_table 1 "missing.ihtb: cannot open" --one-line -- ${cli} table-info ${work}/missing.ihtb)

# The memory budget: runs that do not fit are refused before they allocate (memory_budget.sh).
add_test(NAME cli.memory_budget COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_budget.sh ${cli} ${work}/memory_budget ${expect})

# Damaged copies of a good table.
set(damage ${CMAKE_CURRENT_SOURCE_DIR}/damage_table.sh)
add_test(NAME cli.damaged_tables COMMAND ${damage} ${cli} ${work}/damaged ${expect})

# isohull extract
cli_test(extract_help 0 "--validate" -- ${cli} extract --help)
cli_test(extract_sphere 0 "\"euler_characteristic\":2" -- ${cli} extract --expr "x^2+y^2+z^2" --dims 33,31,29 --iso 0.5 --stats --validate --out ${work}/sphere.ply)
cli_test(extract_s3 0 "\"boundary_ridges\":0,\"euler_characteristic\":0" -- ${cli} extract --expr "x^2+y^2+z^2+t^2" --dims 13,12,11,10 --iso 0.5 --stats --validate --out ${work}/s3.off)
cli_test(extract_5d 0 "\"manifold\":true,\"oriented\":true,\"boundary_on_grid_boundary\":true" -- ${cli} extract --expr "sin(3*x)+cos(2*y)+z*t-u" --dims 6,5,5,4,4 --iso 0.1 --stats --validate --out ${work}/five.vtu)
cli_test(extract_bad_iso 1 "isovalue 'abc' is not a number" --one-line -- ${cli} extract --expr "x" --dims 4 --iso abc)
cli_test(extract_missing 1 "nothing.nrrd: cannot open" --one-line -- ${cli} extract ${work}/nothing.nrrd --iso 1)
cli_test(extract_bad_expr 1 "--expr:" --one-line -- ${cli} extract --expr "x+*y" --dims 4,4 --iso 1)
cli_test(extract_no_input 1 "INPUT file, --time-series or --expr" --one-line -- ${cli} extract --iso 1)
cli_test(extract_ply_4d 1 ".ply holds 3D" --one-line -- ${cli} extract --expr "x^2+y^2+z^2+t^2" --dims 5,5,5,5 --iso 0.5 --out ${work}/x.ply)
cli_test(extract_huge_dims 1 "exceed" --one-line -- ${cli} extract --expr "x" --dims 100000,100000,100 --iso 0)
# Zero extent would put every vertex at one point (issue 14, item 8).
# +inf and -inf are missing data, as NaN is: a band of the sphere between them, validated (no
# non-finite coordinate), on both backends (cli.backends_identical compares the bytes).
cli_test(extract_infinities 0 "\"vertices\":316,\"simplices\":536.*\"simplicial_complex\":true,\"manifold\":true" --
         ${cli} extract --expr "x<0 ? 1/0 : (x>0.5 ? -1/0 : x^2+y^2+z^2)" --dims 20,20,20 --bounds -1:1,-1:1,-1:1 --iso 0.5 --validate --stats --quiet
         --out ${work}/infinities.ply)
cli_test(extract_zero_bounds 1 "^isohull: error: --bounds: axis 0 runs from 0 to 0 \\(8 samples need two different, finite ends\\)$" --one-line -- ${cli} extract --expr "x^2+y^2+z^2" --dims 8,8,8 --bounds 0:0,-1:1,-1:1 --iso 0.5 --out ${work}/zero.ply)
# isohull interval: the paper's §5.2 example (its counts with the hull below the levels; 4184
# tetrahedra on the extractor's side), and the outputs, errors and backends (interval.sh).
set(paper_sphere --expr "(x-.5)^2+(y-.5)^2+(z-.5)^2" --dims 14,14,14 --bounds 0:1,0:1,0:1 --range .35:.37)
cli_test(interval_help 0 "--hull-below" -- ${cli} interval --help)
add_test(NAME cli.interval_at_t COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interval_at_t.sh ${cli} ${work}/interval_at_t)
cli_test(interval_paper 0 "\"vertices\":1496,\"simplices\":4204,.*\"negative_volume\":0" -- ${cli} interval ${paper_sphere} --hull-below --stats --validate)
cli_test(interval_paper_own_side 0 "\"vertices\":1496,\"simplices\":4184,.*\"negative_volume\":0" -- ${cli} interval ${paper_sphere} --stats --validate)
if(TARGET isohull_vulkan)
  add_test(NAME cli.interval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interval.sh ${cli} ${work}/interval vulkan)
  set_tests_properties(cli.interval PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
else()
  add_test(NAME cli.interval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interval.sh ${cli} ${work}/interval)
endif()
# NetCDF input: a file of two variables (written first, by make_netcdf.cpp) needs --var.
add_executable(isohull-test-make-netcdf make_netcdf.cpp)
target_link_libraries(isohull-test-make-netcdf PRIVATE PkgConfig::NETCDF)
add_test(NAME cli.netcdf_write COMMAND isohull-test-make-netcdf ${work}/two.nc)
set_tests_properties(cli.netcdf_write PROPERTIES FIXTURES_SETUP netcdf_file)
cli_test(netcdf_var 0 "\"dim\":3,.*\"manifold\":true,\"oriented\":true,\"boundary_on_grid_boundary\":true" --
         ${cli} extract ${work}/two.nc --var b --iso 0.5 --stats --validate --out ${work}/b.vtu)
cli_test(netcdf_needs_var 1 "two.nc: 2 variables, give the one to read \\(--var, or variable= in Python\\): a, b" --one-line --
         ${cli} extract ${work}/two.nc --iso 0.5)
# Real data with missing values validates, holes and all (skipped without the fetched file).
add_test(NAME cli.netcdf_ocean_validate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ocean_validate.sh ${cli})
set_tests_properties(cli.netcdf_ocean_validate PROPERTIES SKIP_RETURN_CODE 77)
# isohull render: the picture checked in the PNG (coverage, shading, time), under validation.
if(TARGET isohull_render)
  add_test(NAME cli.render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render.sh ${cli} ${work}/render)
  set_tests_properties(cli.render PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
endif()
# isohull view in a window on Xvfb (Debian's xvfb; xdotool for real input), under validation.
find_program(XVFB_RUN xvfb-run)
if(TARGET isohull_view AND XVFB_RUN)
  add_test(NAME cli.view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view.sh ${cli} ${work}/view)
  set_tests_properties(cli.view PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
elseif(TARGET isohull_view)
  message(WARNING "xvfb-run not found (Debian: xvfb): cli.view is not registered")
endif()
# mpirun -n 1..4 isohull extract: the single process's bytes (Debian: openmpi-bin).
find_program(MPIRUN mpirun)
if(TARGET isohull_mpi AND MPIRUN)
  add_test(NAME cli.mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi.sh ${cli} ${work}/mpi $<TARGET_FILE:isohull-test-make-netcdf>)
endif()
# A grid past 2^31 cells (1300^3 u8, 2.2 GB written to the work folder and removed; about 30 s
# and 5 GB of memory), its counts worked out by hand.
add_test(NAME cli.big_grid COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/big_grid.sh ${cli} ${work}/big_grid)
# SIGINT, SIGTERM and SIGHUP while writing leave nothing behind; 255-byte output names work.
add_test(NAME cli.signals_leave_nothing COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh ${cli} ${work}/signals)
set_tests_properties(cli.signals_leave_nothing PROPERTIES SKIP_RETURN_CODE 77)
cli_test(netcdf_unknown_var 1 "two.nc: no variable 'c' \\(candidates: a, b\\)" --one-line -- ${cli} extract ${work}/two.nc --var c --iso 0.5)
set_tests_properties(cli.netcdf_var cli.netcdf_needs_var cli.netcdf_unknown_var PROPERTIES FIXTURES_REQUIRED netcdf_file)
cli_test(var_not_netcdf 1 "a variable to read is for NetCDF files only" --one-line -- ${cli} extract ${work}/two.npy --var a --iso 0.5)
cli_test(var_with_expr 1 "--var is for NetCDF input, not --expr" --one-line -- ${cli} extract --expr "x" --dims 4 --iso 0 --var a)
add_test(NAME cli.extract_threads_identical COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_output.sh ${cli} ${work}/threads)
cli_test(extract_normals 0 "property float nx" -- sh -c "${cli} extract --expr 'x^2+y^2+z^2' --dims 20,20,20 --iso 0.5 --normals --out ${work}/n.ply --quiet && head -c 400 ${work}/n.ply")
add_test(NAME cli.extract_time_series COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/time_series.sh ${cli} ${work}/series)
cli_test(extract_times_alone 1 "--times goes with --time-series" --one-line -- ${cli} extract ${work}/nothing.npy --iso 1 --times 0,1)
add_test(NAME cli.extract_rectilinear COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rectilinear.sh ${cli} ${work}/rectilinear)
add_test(NAME cli.check_intersections COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_intersections.sh ${cli} ${work}/intersections ${expect})
add_test(NAME cli.direct COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/direct.sh ${cli} ${work}/direct ${expect})
cli_test(extract_coords_size 1 "z3.txt: grid axis 2 has 3 coordinates for 4 vertices" --one-line --
         sh -c "printf '0 1 2' > ${work}/z3.txt && head -c 120 /dev/zero > ${work}/z.raw && ${cli} extract ${work}/z.raw --type u8 --dims 6,5,4 --coords 2=${work}/z3.txt --iso 1")
cli_test(extract_coords_monotonic 1 "not strictly monotonic" --one-line --
         sh -c "printf '0 1 1 2' > ${work}/z4.txt && head -c 120 /dev/zero > ${work}/z4.raw && ${cli} extract ${work}/z4.raw --type u8 --dims 6,5,4 --coords 2=${work}/z4.txt --iso 1")
cli_test(extract_coords_axis 1 "AXIS from 0 to 2" --one-line --
         sh -c "printf '0 1 2 3' > ${work}/za.txt && head -c 120 /dev/zero > ${work}/za.raw && ${cli} extract ${work}/za.raw --type u8 --dims 6,5,4 --coords 3=${work}/za.txt --iso 1")
cli_test(extract_normals_4d 1 "--normals needs a 3D volume" --one-line -- ${cli} extract --expr "x^2+y^2+z^2+t^2" --dims 5,5,5,5 --iso 0.5 --normals --out ${work}/n4.off)

cli_test(sample_exponent 0 "\"entries\":1000," -- ${cli} table cube 3 --stats --sample 1e3)
cli_test(seed_negative 2 "--seed: '-1' is not a whole number from 0 to 18446744073709551615" --one-line -- ${cli} table cube 3 --stats --sample 5 --seed -1)
cli_test(table_info_directory 1 ": not a regular file" --one-line -- ${cli} table-info ${CMAKE_CURRENT_SOURCE_DIR})
cli_test(table_out_with_bad_json 1 "nodir/t.json: cannot create file" --one-line --
         sh -c "${cli} table cube 3 --out ${work}/never.ihtb --json ${work}/nodir/t.json; rc=\$?; test ! -e ${work}/never.ihtb && exit \$rc")
cli_test(unknown_command 2 "unknown command 'frobnicate' .commands: extract, .*table-info." --one-line -- ${cli} frobnicate)
cli_test(empty_out 2 "--out: an empty file name" --one-line -- sh -c "${cli} extract --expr x --dims 4 --iso 0 --out ''")

# isohull slice: a sliceable mesh from extract, cut by a time, an axis coordinate and a plane.
cli_test(slice_help 0 "--hyperplane" -- ${cli} slice --help)
cli_test(extract_ihmesh 0 "\"simplices\":" -- ${cli} extract --expr "(x-0.5*t)^2+y^2+z^2" --dims 24,22,20,12 --iso 0.2 --stats --out ${work}/moving.ihmesh)
cli_test(slice_time 0 "\"dim\":3.*\"manifold\":true,\"oriented\":true,\"boundary_on_grid_boundary\":true,\"boundary_ridges\":0,\"euler_characteristic\":2" --
  ${cli} slice ${work}/moving.ihmesh --t 0.37 --validate --stats --out ${work}/at.ply)
cli_test(slice_axis 0 "\"boundary_on_grid_boundary\":true,\"boundary_ridges\":[1-9][0-9]*,\"euler_characteristic\":0" --
  ${cli} slice ${work}/moving.ihmesh --axis 1 --at 0.05 --validate --stats --out ${work}/axis.vtu)
cli_test(slice_hyperplane 0 "\"normal\":\\[1,0,0,1\\].*\"manifold\":true,\"oriented\":true,\"boundary_on_grid_boundary\":null,\"boundary_ridges\":0,\"euler_characteristic\":2" --
  ${cli} slice ${work}/moving.ihmesh --hyperplane 1,0,0,1:0.2 --validate --stats --out ${work}/tilted.off)
# A fixture, not DEPENDS: a run of the slice tests alone (ctest -R slice) makes the mesh first.
set_tests_properties(cli.extract_ihmesh PROPERTIES FIXTURES_SETUP moving_ihmesh)
set_tests_properties(cli.slice_time cli.slice_axis cli.slice_hyperplane PROPERTIES FIXTURES_REQUIRED moving_ihmesh)
add_test(NAME cli.slice_frame COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slice_frame.sh ${cli} ${work}/slice_frame)
add_test(NAME cli.slice_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slice_errors.sh ${cli} ${work}/slice_errors)
cli_test(extract_ihmesh_normals 1 "n.ihmesh: normals are written to .ply and .obj only" --one-line -- ${cli} extract --expr "x^2+y^2+z^2" --dims 8,8,8 --iso 0.5 --normals --out ${work}/n.ihmesh)

# extract --at-t and --frames: the time slices of the extracted mesh; isohull morph.
cli_test(extract_at_t 0 "\"dim\":3,.*\"mesh_dim\":4,.*\"t\":0.37,.*\"manifold\":true,\"oriented\":true,\"boundary_on_grid_boundary\":true,\"boundary_ridges\":0,\"euler_characteristic\":2" --
  ${cli} extract --expr "(x-0.5*t)^2+y^2+z^2" --dims 32,32,32,16 --bounds -1:1,-1:1,-1:1,0:1 --iso 0.2 --at-t 0.37 --validate --stats --out ${work}/at_t.ply)
cli_test(extract_at_t_range 1 "--at-t 2 is outside the time range, 0 to 1" --one-line --
  ${cli} extract --expr "x^2+y^2+t" --dims 5,5,3 --bounds -1:1,-1:1,0:1 --iso 0.5 --at-t 2 --out ${work}/never.off)
cli_test(extract_frames_zero 1 "--frames 0: give 1 or more" --one-line -- ${cli} extract --expr "x+t" --dims 5,3 --iso 0 --frames 0 --out ${work}/f%d.off)
add_test(NAME cli.extract_at_t_frame COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/at_t.sh ${cli} ${work}/at_t)
add_test(NAME cli.extract_frames COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/frames.sh ${cli} ${work}/frames)
# extract --iso A,B,C: a mesh an isovalue from one read (on Vulkan one upload), each --iso alone's bytes.
if(TARGET isohull_vulkan)
  add_test(NAME cli.extract_batch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch.sh ${cli} ${work}/batch vulkan)
else()
  add_test(NAME cli.extract_batch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch.sh ${cli} ${work}/batch)
endif()
# extract A B C: a mesh a file, read and (on Vulkan) uploaded ahead, each the file alone's bytes.
if(TARGET isohull_vulkan)
  add_test(NAME cli.extract_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/inputs.sh ${cli} ${work}/inputs vulkan)
else()
  add_test(NAME cli.extract_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/inputs.sh ${cli} ${work}/inputs)
endif()
cli_test(morph_help 0 "--expr-b" -- ${cli} morph --help)
add_test(NAME cli.morph COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/morph.sh ${cli} ${work}/morph)

# The Vulkan backend (lavapipe in CI) writes the CPU's bytes; clear errors where it cannot run.
if(TARGET isohull_vulkan)
  add_test(NAME cli.backends_identical COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_backend_output.sh ${cli} ${work}/backends)
  cli_test(vulkan_no_device 1 "no Vulkan device matches 'nosuch'" --one-line -- ${cli} extract --expr "x" --dims 4 --iso 0 --backend vulkan --device nosuch)
  # Device faults, injected (host/README.md, "GPU faults"): one line, exit 1, nothing written.
  cli_test(vulkan_device_lost 1 "^isohull: error: Vulkan device .* was lost \\(VK_ERROR_DEVICE_LOST\\). --backend cpu gives the same output$" --one-line --
           env ISOHULL_VULKAN_FAULT=device-lost ${cli} extract --expr "x^2+y^2+z^2" --dims 20,20,20 --iso 0.5 --backend vulkan --out ${work}/lost.ply)
  cli_test(vulkan_hung 1 "^isohull: error: Vulkan device .* did not finish its work in 0.5 s, taken as hung" --one-line --
           env ISOHULL_VULKAN_FAULT=hang ISOHULL_VULKAN_TIMEOUT=0.5 ${cli} interval --expr "x^2+y^2+z^2" --dims 20,20,20 --range 0.3:0.5 --backend vulkan --out ${work}/hung.vtu)
  cli_test(vulkan_out_of_memory 1 "out of memory for a buffer of [0-9]+ bytes \\(injected\\), even in slabs of [0-9]+ bytes a binding. --backend cpu" --one-line --
           env ISOHULL_VULKAN_FAULT=oom-above=1024 ${cli} extract --expr "x^2+y^2+z^2" --dims 40,40,40 --iso 0.5 --backend vulkan --out ${work}/oom.ply)
  # A mesh the device has no memory for is sliced on the CPU, with a note, to the CPU's bytes.
  cli_test(vulkan_slice_out_of_memory 0 "note: .* ran out of memory: the slice was made on the CPU" --
           sh -c "${cli} extract --expr '(x-0.5*t)^2+y^2+z^2' --dims 24,24,24,6 --iso 0.2 --backend cpu --quiet --out ${work}/oom4.ihmesh && ${cli} slice ${work}/oom4.ihmesh --t 0.4 --backend cpu --quiet --out ${work}/oom_cpu.off && ISOHULL_VULKAN_FAULT=oom-above=4096 ${cli} slice ${work}/oom4.ihmesh --t 0.4 --backend vulkan --out ${work}/oom_gpu.off && cmp ${work}/oom_cpu.off ${work}/oom_gpu.off")
  set_tests_properties(cli.backends_identical cli.vulkan_no_device PROPERTIES
    ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache;ISOHULL_VULKAN_VALIDATION=1")
endif()
cli_test(bad_backend 1 "--backend must be cpu, vulkan or auto" --one-line -- ${cli} extract --expr "x" --dims 4 --iso 0 --backend gpu)
# The bytes recorded before the library was restructured: a refactor keeps the output.
# Every command, every dimension it takes, random fields with missing values: the same bytes on
# 1 and 3 threads and on both backends (issue 14's rule for new commands).
add_test(NAME cli.determinism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh ${cli} ${work}/determinism)
set_tests_properties(cli.determinism PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache")
add_test(NAME cli.output_checksums COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_checksums.sh ${cli} ${work}/checksums)

# extract --at-t on the ocean file (tests/data/fetch.sh; skipped without it): every stored month
# is that month's own 3D surface, although its times are thousands of hours.
add_executable(test_cli_at_t_months test_at_t_months.cpp)
target_link_libraries(test_cli_at_t_months PRIVATE isohull_test_support isohull_cpu isohull_io GTest::gtest_main)
target_compile_definitions(test_cli_at_t_months PRIVATE ISOHULL_CLI="$<TARGET_FILE:isohull>")
add_dependencies(test_cli_at_t_months isohull)
gtest_discover_tests(test_cli_at_t_months DISCOVERY_TIMEOUT 60)
