corridor_add_library(safety
  SOURCES swept_ellipsoid.cc exact_safety_test.cc distance_field_safety_test.cc
          safety_internal.cc cost.cc
  DEPENDS corridor::map)
