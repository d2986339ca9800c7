corridor_add_test(safety_test
  SOURCES safety_test.cc
  DEPENDS corridor::safety)
# The eigenvalue bound is internal to the module but is what makes the fast path conservative.
target_include_directories(safety_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
