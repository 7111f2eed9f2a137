find_package(GTest REQUIRED)
include(GoogleTest)

add_library(isohull_test_checks STATIC tables/patch_checks.cpp)
target_link_libraries(isohull_test_checks PUBLIC isohull_tables)

function(isohull_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE isohull_test_checks isohull_builtin_tables GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

isohull_test(test_patches tables/test_patches.cpp)
isohull_test(test_tables tables/test_tables.cpp)
isohull_test(test_matching tables/test_matching.cpp)
isohull_test(test_symmetry tables/test_symmetry.cpp)
isohull_test(test_polytope tables/test_polytope.cpp)
