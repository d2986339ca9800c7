corridor_add_test(availability_test
  SOURCES availability_test.cc
  DEPENDS corridor::availability)
corridor_add_test(sky_view_decision_test
  SOURCES sky_view_decision_test.cc
  DEPENDS corridor::availability)
