corridor_add_test(navigation_test
  SOURCES navigation_test.cc
  DEPENDS corridor::navigation)
