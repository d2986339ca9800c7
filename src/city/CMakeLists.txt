corridor_add_library(city
  SOURCES city_model.cc
  DEPENDS corridor::map)
