corridor_add_test(availability_test
  SOURCES availability_test.cc
  DEPENDS corridor::availability)
