corridor_add_library(city
  SOURCES city_model.cc cityjson.cc shell_check.cc voxelize.cc
  DEPENDS corridor::map corridor::core nlohmann_json::nlohmann_json)

# OpenStreetMap (libosmium, header-only: XML through expat, .bz2/.gz through bzip2/zlib, PBF
# through protozero + zlib) and OctoMap (liboctomap) readers (owned by the georeferencing part
# of issue 13).
find_path(OSMIUM_INCLUDE_DIR osmium/osm.hpp REQUIRED)
find_path(PROTOZERO_INCLUDE_DIR protozero/pbf_reader.hpp REQUIRED)
find_package(octomap REQUIRED CONFIG)
target_sources(corridor_city PRIVATE osm_reader.cc octomap_reader.cc)
target_include_directories(corridor_city SYSTEM PRIVATE ${OSMIUM_INCLUDE_DIR}
                           ${PROTOZERO_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(corridor_city PRIVATE EXPAT::EXPAT BZip2::BZip2 ZLIB::ZLIB Threads::Threads
                      ${OCTOMAP_LIBRARIES})
# GCC 12 reports a false -Wstringop-overread inside libosmium's object builder (inlined from its
# headers into this file).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(osm_reader.cc PROPERTIES COMPILE_OPTIONS "-Wno-stringop-overread")
endif()
