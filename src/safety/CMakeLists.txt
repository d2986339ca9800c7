corridor_add_library(safety
  SOURCES swept_ellipsoid.cc exact_safety.cc distance_field_safety.cc
          safety_internal.cc cost.cc
  DEPENDS corridor::map)
