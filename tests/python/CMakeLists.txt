# pytest under the interpreter the module was built for; the tests compare with scikit-image
# (Debian: python3-pytest python3-skimage python3-scipy).
add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "PYTHONPATH=${ISOHULL_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1" TIMEOUT 600)
# A sanitizer build's module needs the sanitizer runtimes loaded before the interpreter, which
# is not instrumented (.ci/sanitizers gives them); leaks are not checked there: the interpreter
# keeps its objects at exit by design (the C++ tests check the library's leaks).
set(ISOHULL_TEST_PYTHON_PRELOAD "" CACHE STRING "libraries to LD_PRELOAD into the Python tests (a sanitizer build's runtimes)")
if(ISOHULL_TEST_PYTHON_PRELOAD)
  set_property(TEST python.pytest APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=${ISOHULL_TEST_PYTHON_PRELOAD};ASAN_OPTIONS=detect_leaks=0")
endif()

# The C++ side of tests/bench/python_vs.py: the library call that isohull.extract makes, on
# the same .npy, timed the same way.
if(ISOHULL_BUILD_BENCHMARKS)
  add_executable(isohull-bench-python-baseline ${PROJECT_SOURCE_DIR}/tests/bench/python_baseline.cpp)
  target_link_libraries(isohull-bench-python-baseline PRIVATE isohull_extractor isohull_io)
  set_target_properties(isohull-bench-python-baseline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${ISOHULL_PROGRAM_DIR})
endif()
