corridor_add_test(safety_test
  SOURCES safety_test.cc
  DEPENDS corridor::safety)
# The eigenvalue bound is internal to the module but is what makes the fast path conservative.
target_include_directories(safety_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Issue 7 item 5: near-singular, rank-deficient and indefinite shapes against a long double oracle.
corridor_add_test(safety_near_singular_test
  SOURCES near_singular_test.cc
  DEPENDS corridor::safety)
