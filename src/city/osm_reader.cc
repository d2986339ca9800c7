#include "corridor/city/osm_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <osmium/area/assembler.hpp>
#include <osmium/area/multipolygon_manager.hpp>
#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/relations/manager_util.hpp>
#include <osmium/tags/tags_filter.hpp>
#include <osmium/visitor.hpp>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "corridor/core/files.h"

namespace corridor::city {
namespace {

bool is_building(const osmium::TagList& tags) {
  const char* building = tags.get_value_by_key("building");
  const char* part = tags.get_value_by_key("building:part");
  return (building != nullptr && std::strcmp(building, "no") != 0) ||
         (part != nullptr && std::strcmp(part, "no") != 0);
}

std::vector<Vec3> ring_points(const osmium::NodeRefList& ring, double z) {
  std::vector<Vec3> points;
  for (const osmium::NodeRef& n : ring) {
    const Vec3 p(n.location().lon(), n.location().lat(), z);
    if (points.empty() || points.back() != p) points.push_back(p);
  }
  if (points.size() > 1 && points.front() == points.back()) points.pop_back();
  return points;
}

// The OSM API refuses ways of more than 2,000 nodes; a building way ten times longer is not map
// data, and the area assembler's work grows faster than linearly with a ring's self-crossings (a
// 1,000,000-node way took minutes). Refused before the assembler sees it.
constexpr std::size_t kMaxBuildingWayNodes = 20'000;

// The tallest building stands 828 m: a taller top (height=1e308, building:levels=1e306) is not
// a building, and extruded it would leave the building out of the map (its nodes free).
constexpr double kMaxBuildingHeight_m = 1000.0;

// Thrown from a handler to end the read with a message (caught in read_osm_file).
struct RefusedWay : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The first building way whose nodes are not all in the file.
class MissingNodeCheck : public osmium::handler::Handler {
 public:
  explicit MissingNodeCheck(OsmReadStats& stats) : stats_(stats) {}
  void node(const osmium::Node&) { ++stats_.nodes; }
  void relation(const osmium::Relation&) { ++stats_.relations; }
  void way(const osmium::Way& way) {
    ++stats_.ways;
    if (way.nodes().size() > kMaxBuildingWayNodes && is_building(way.tags())) {
      throw RefusedWay("way " + std::to_string(way.id()) + " (a building) has " +
                       std::to_string(way.nodes().size()) + " nodes, more than the " +
                       std::to_string(kMaxBuildingWayNodes) +
                       " a building outline may have (OpenStreetMap allows 2000 per way)");
    }
    for (const osmium::NodeRef& n : way.nodes()) {
      if (n.location().valid()) continue;
      if (!is_building(way.tags())) {
        ++stats_.ways_with_missing_nodes;
        return;
      }
      if (error.empty()) {
        error = "way " + std::to_string(way.id()) + " (a building) refers to node " +
                std::to_string(n.ref()) +
                ", which the file does not contain: the extract cuts this building. Extract "
                "with complete ways (osmium extract --strategy complete_ways, or Overpass "
                "'(way[building](bbox);>;);'), or cut the map with map.bounds instead";
      }
      return;
    }
    if (!is_building(way.tags())) return;
    // The area assembler needs a closed ring of at least 4 node references (3 distinct).
    if (!way.ends_have_same_location() || way.nodes().size() < 4) {
      ++stats_.buildings_not_closed;
      return;
    }
    // Kept in case the assembler refuses the ring (a self-intersecting outline).
    RawBuilding raw;
    raw.ring = ring_points(way.nodes(), 0.0);
    raw.tags.reserve(way.tags().size());
    for (const osmium::Tag& tag : way.tags()) raw.tags.emplace_back(tag.key(), tag.value());
    closed_buildings.emplace(way.id(), std::move(raw));
  }
  std::string error;
  struct RawBuilding {
    std::vector<Vec3> ring;
    std::vector<std::pair<std::string, std::string>> tags;
  };
  std::map<osmium::object_id_type, RawBuilding> closed_buildings;

 private:
  OsmReadStats& stats_;
};

struct Heights {
  double base = 0.0;  // above the ground
  double top = 0.0;   // above the ground
  const char* source = "default";
};

// Tags of a way kept for later (libosmium's buffers are gone by then).
struct StoredTags {
  const std::vector<std::pair<std::string, std::string>>& tags;
  const char* get_value_by_key(const char* key) const {
    for (const auto& [k, v] : tags) {
      if (k == key) return v.c_str();
    }
    return nullptr;
  }
  bool has_key(const char* key) const { return get_value_by_key(key) != nullptr; }
};

template <class Tags>
Heights building_heights(const Tags& tags, const OsmReadOptions& o, OsmReadStats& stats) {
  Heights h;
  const char* height = tags.get_value_by_key("height");
  // NaN where a tag is absent or unparsable (NaN > 0 is false). Plain doubles rather than
  // optionals: GCC 12 reports the optional's value as maybe-uninitialized once this is inlined.
  constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
  const double height_m = height != nullptr ? parse_osm_metres(height).value_or(kAbsent) : kAbsent;
  if (height != nullptr && std::isnan(height_m)) ++stats.height_unparsable;
  const char* levels = tags.get_value_by_key("building:levels");
  const double level_count =
      levels != nullptr ? parse_osm_metres(levels).value_or(kAbsent) : kAbsent;
  if (height_m > 0.0) {
    h.top = height_m;
    h.source = "height";
  } else if (level_count > 0.0) {
    h.top = level_count * o.level_height_m;
    if (const char* roof = tags.get_value_by_key("roof:height")) {
      if (const auto r = parse_osm_metres(roof); r && *r > 0.0) h.top += *r;
    }
    h.source = "levels";
  } else {
    h.top = o.default_building_height_m;
  }
  if (const char* min = tags.get_value_by_key("min_height")) {
    if (const auto m = parse_osm_metres(min); m && *m >= 0.0 && *m < h.top) h.base = *m;
  } else if (const char* min_level = tags.get_value_by_key("building:min_level")) {
    if (const auto m = parse_osm_metres(min_level); m && *m >= 0.0) {
      h.base = std::min(*m * o.level_height_m, 0.5 * h.top);
    }
  }
  return h;
}

// One polygon of an area: its outer ring and holes, (lon, lat) at z = 0.
struct Polygon {
  std::vector<Vec3> outer;
  std::vector<std::vector<Vec3>> holes;
};

std::vector<Polygon> area_polygons(const osmium::Area& area) {
  std::vector<Polygon> polygons;
  for (const osmium::OuterRing& outer : area.outer_rings()) {
    Polygon p;
    p.outer = ring_points(outer, 0.0);
    if (p.outer.size() < 3) continue;
    for (const osmium::InnerRing& inner : area.inner_rings(outer)) {
      std::vector<Vec3> hole = ring_points(inner, 0.0);
      if (hole.size() >= 3) p.holes.push_back(std::move(hole));
    }
    polygons.push_back(std::move(p));
  }
  return polygons;
}

std::vector<Vec3> at_height(std::vector<Vec3> ring, double z) {
  for (Vec3& p : ring) p.z() = z;
  return ring;
}

// Floor, roof and one wall per ring edge: a closed shell (every edge shared by two faces).
CitySolid extrude(const std::vector<Polygon>& polygons, double z0, double z1) {
  CitySolid solid;
  for (const Polygon& polygon : polygons) {
    CitySurface floor, roof;
    floor.semantic = SurfaceSemantic::kGround;
    roof.semantic = SurfaceSemantic::kRoof;
    floor.outer = at_height(polygon.outer, z0);
    roof.outer = at_height(polygon.outer, z1);
    std::vector<const std::vector<Vec3>*> rings = {&polygon.outer};
    for (const std::vector<Vec3>& hole : polygon.holes) {
      rings.push_back(&hole);
      floor.inner.push_back(at_height(hole, z0));
      roof.inner.push_back(at_height(hole, z1));
    }
    for (const std::vector<Vec3>* ring : rings) {
      for (std::size_t a = 0; a < ring->size(); ++a) {
        const Vec3& p = (*ring)[a];
        const Vec3& q = (*ring)[(a + 1) % ring->size()];
        CitySurface wall;
        wall.semantic = SurfaceSemantic::kWall;
        wall.outer = {Vec3(p.x(), p.y(), z0), Vec3(q.x(), q.y(), z0), Vec3(q.x(), q.y(), z1),
                      Vec3(p.x(), p.y(), z1)};
        solid.surfaces.push_back(std::move(wall));
      }
    }
    solid.surfaces.push_back(std::move(floor));
    solid.surfaces.push_back(std::move(roof));
  }
  return solid;
}

}  // namespace

std::optional<double> parse_osm_metres(const char* text) {
  if (text == nullptr) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || errno != 0 || !std::isfinite(v)) return std::nullopt;
  while (*end == ' ') ++end;
  if (*end == 'm' && end[1] == '\0') return v;
  if (*end != '\0') return std::nullopt;  // "40 ft", "3;4", "12'6\""
  return v;
}

namespace {

// `path` names the data in messages; `file` is where libosmium reads it from.
Result<CityModel> read_osm_file(const osmium::io::File& file, const std::string& path,
                                const OsmReadOptions& options, OsmReadStats* stats_out) {
  OsmReadStats stats;
  CityModel model;
  model.source_file = path;
  model.format = "osm";
  model.crs = "EPSG:4326";
  model.crs_as_written = "WGS84 longitude/latitude (OSM)";
  try {
    osmium::area::Assembler::config_type config;
    osmium::TagsFilter filter{false};
    filter.add_rule(true, osmium::TagMatcher{"building"});
    filter.add_rule(true, osmium::TagMatcher{"building:part"});
    osmium::area::MultipolygonManager<osmium::area::Assembler> manager{config, filter};
    osmium::relations::read_relations(file, manager);

    using Index = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
    Index index;
    osmium::handler::NodeLocationsForWays<Index> locations{index};
    locations.ignore_errors();
    MissingNodeCheck check(stats);

    osmium::io::Reader reader{file, osmium::io::read_meta::no};
    osmium::io::Header header = reader.header();
    model.version = header.get("version", "0.6");
    std::set<osmium::object_id_type> assembled_ways;
    auto add_building = [&](const std::string& id, const auto& tags,
                            const std::vector<Polygon>& polygons) {
      const Heights h = building_heights(tags, options, stats);
      if (!(h.top <= kMaxBuildingHeight_m)) {
        char top[32];
        std::snprintf(top, sizeof top, "%g", h.top);
        throw RefusedWay(id + " (a building): its " + h.source + " tags give a top " + top +
                         " m above the ground, more than the " +
                         std::to_string(int(kMaxBuildingHeight_m)) + " m a building may have");
      }
      CityObject object;
      object.id = id;
      object.type =
          tags.has_key("building:part") && !tags.has_key("building") ? "building:part" : "building";
      object.label = Label::kBuilding;
      CitySolid solid = extrude(polygons, options.ground_z + h.base, options.ground_z + h.top);
      if (solid.surfaces.empty()) {
        ++stats.areas_failed;
        return;
      }
      object.solids.push_back(std::move(solid));
      object.ground_z = options.ground_z;
      object.ground_source = GroundSource::kNone;
      object.measured_height_m = h.top;
      object.height_source = h.source;
      if (options.bounds && !options.bounds->intersects(object_box(object))) {
        ++model.objects_outside_bounds;
        return;
      }
      ++model.count_by_type[object.type];
      ++model.count_by_height_source[object.height_source];
      ++model.count_by_ground_source[std::string(to_string(object.ground_source))];
      model.objects.push_back(std::move(object));
    };
    auto on_areas = [&](osmium::memory::Buffer&& buffer) {
      for (const osmium::Area& area : buffer.select<osmium::Area>()) {
        if (!is_building(area.tags())) continue;
        // The assembler emits an empty area for rings it cannot build; a way's ring is then
        // taken as drawn below.
        std::vector<Polygon> polygons = area_polygons(area);
        if (polygons.empty()) {
          if (!area.from_way()) ++stats.areas_failed;
          continue;
        }
        if (area.from_way()) assembled_ways.insert(area.orig_id());
        add_building(
            std::string(area.from_way() ? "way/" : "relation/") + std::to_string(area.orig_id()),
            area.tags(), polygons);
      }
    };
    osmium::apply(reader, locations, check, manager.handler(on_areas));
    reader.close();
    if (!check.error.empty()) {
      return make_error(ErrorCode::kInvalidInput, path + ": " + check.error);
    }
    // Closed building ways the assembler refused (a self-intersecting outline, duplicate
    // nodes): extruded from the ring as drawn rather than lost; the voxelizer's even-odd rule
    // takes a bow-tie as what it encloses.
    for (const auto& [way_id, raw] : check.closed_buildings) {
      if (assembled_ways.count(way_id) != 0 || raw.ring.size() < 3) continue;
      ++stats.outlines_as_drawn;
      add_building("way/" + std::to_string(way_id), StoredTags{raw.tags}, {Polygon{raw.ring, {}}});
    }
    manager.for_each_incomplete_relation(
        [&](const osmium::relations::RelationHandle&) { ++stats.incomplete_relations; });
  } catch (const RefusedWay& e) {
    return make_error(ErrorCode::kInvalidInput, path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidInput, path + ": out of memory while reading OSM data");
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (what.size() > 300) what.resize(300);
    return make_error(ErrorCode::kInvalidInput,
                      path + ": not readable as OpenStreetMap data (" + what + ")");
  }
  if (model.objects.empty()) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": no buildings (closed ways or multipolygons tagged building=*)" +
                          (model.objects_outside_bounds > 0 ? " inside map.bounds" : ""));
  }
  update_box(model);
  if (stats_out != nullptr) *stats_out = stats;
  return model;
}

}  // namespace

Result<CityModel> read_osm(const std::string& path, const OsmReadOptions& options,
                           OsmReadStats* stats) {
  // libosmium streams the file (and decompresses it): it is checked, not read, here.
  if (Status ok =
          check_regular_file(path, std::size_t(options.max_file_bytes), "an OpenStreetMap file");
      !ok) {
    return ok.error();
  }
  try {
    return read_osm_file(osmium::io::File(path), path, options, stats);
  } catch (const std::exception& e) {  // an unknown file name suffix
    return make_error(ErrorCode::kInvalidInput,
                      path + ": not readable as OpenStreetMap data (" + e.what() + ")");
  }
}

Result<CityModel> parse_osm(std::string_view data, const std::string& source_name,
                            const std::string& format, const OsmReadOptions& options,
                            OsmReadStats* stats) {
  if (format != "osm" && format != "pbf") {
    return make_error(ErrorCode::kInvalidInput,
                      source_name + ": OSM data format must be osm or pbf, got " + format);
  }
  return read_osm_file(osmium::io::File(data.data(), data.size(), format), source_name, options,
                       stats);
}

}  // namespace corridor::city
