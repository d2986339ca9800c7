#include "city_map_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "corridor/city/cityjson.h"
#include "corridor/city/octomap_reader.h"
#include "corridor/city/osm_reader.h"
#include "corridor/city/voxelize.h"
#include "corridor/problem/city_map.h"

namespace corridor {

namespace city_keys {
namespace {

using yaml::Fields;
using yaml::kAnyFinite;
using yaml::kPositive;

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string pair_text(const Vec2& v) { return "[" + number(v.x()) + ", " + number(v.y()) + "]"; }

const YAML::Node* key_or_value(const Fields& f, const char* key) {
  const YAML::Node* v = f.find(key);
  if (v != nullptr && !v->IsNull()) return v;
  return f.find_key(key);
}

std::optional<Vec2> read_pair(yaml::Reader& reader, const Fields& f, const char* key,
                              const char* what) {
  const YAML::Node* node = reader.value_of(f, key);
  if (node == nullptr) return std::nullopt;
  std::array<double, 2> v{};
  if (!reader.numbers_node(*node, f.path_of(key), kAnyFinite, v.data(), 2, f.find_key(key))) {
    return std::nullopt;
  }
  (void)what;
  return Vec2(v[0], v[1]);
}

bool valid_lat_lon(const Vec2& ll) { return std::abs(ll.x()) <= 90.0 && std::abs(ll.y()) <= 180.0; }

// Twice the signed area of a polygon.
double twice_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  }
  return a;
}

}  // namespace

bool names_city_file(const Fields& top) {
  const YAML::Node* map = top.find("map");
  if (map == nullptr || !map->IsMap()) return false;
  for (const auto& entry : *map) {
    if (entry.first.IsScalar() && entry.first.Scalar() == "source") return true;
  }
  return false;
}

void CityScenarioReader::read_map(const Fields& top) {
  city_ = true;
  if (top.has("terrain")) {
    reader_.fail(*top.find_key("terrain"), "terrain",
                 "a map read from a city file (map.source) takes its terrain from the file; "
                 "remove the terrain key");
    return;
  }
  const Fields map =
      reader_.map(top, "map",
                  {"source", "format", "crs", "lod", "bounds", "resolution", "height",
                   "default_building_height", "level_height", "unknown", "occupancy_threshold",
                   "ground_amsl", "height_datum", "voxelization"});
  if (reader_.failed()) return;
  map_node_ = map.node();
  for (const char* key : {"source", "resolution"}) reader_.require(map, key);
  if (reader_.failed()) {
    if (top.has("map") && map.has("origin")) {
      // A mix of the two forms: say which keys belong to which.
    }
    return;
  }
  reader_.string(map, "source", spec_.source);
  spec_.source_node = *key_or_value(map, "source");
  if (!reader_.failed() && spec_.source.empty()) {
    reader_.fail(spec_.source_node, "map.source", "expected a file name, got an empty text");
  }
  if (map.has("format")) {
    reader_.string(map, "format", spec_.format);
    spec_.format_node = *key_or_value(map, "format");
    if (!reader_.failed() && spec_.format != "cityjson" && spec_.format != "cityjsonseq" &&
        spec_.format != "osm" && spec_.format != "octomap") {
      reader_.fail(spec_.format_node, "map.format",
                   "expected cityjson, cityjsonseq, osm or octomap, got '" + spec_.format + "'");
    }
  }
  if (map.has("crs")) {
    reader_.string(map, "crs", spec_.crs);
    spec_.crs_node = *key_or_value(map, "crs");
  }
  reader_.string(map, "lod", spec_.lod);
  reader_.vec3(map, "resolution", kPositive, spec_.resolution);
  reader_.number(map, "height", kPositive, spec_.height);
  if (map.has("height")) spec_.height_node = *key_or_value(map, "height");
  reader_.number(map, "default_building_height", kPositive, spec_.default_building_height);
  reader_.number(map, "level_height", kPositive, spec_.level_height);
  constexpr yaml::Bound kProbability{0.0, 1.0, true, true, "in (0, 1)"};
  reader_.number(map, "occupancy_threshold", kProbability, spec_.occupancy_threshold);
  reader_.number(map, "ground_amsl", kAnyFinite, spec_.ground_amsl);
  reader_.string(map, "height_datum", spec_.height_datum);
  if (const YAML::Node* unknown = reader_.value_of(map, "unknown")) {
    reader_.string(map, "unknown", spec_.unknown);
    if (!reader_.failed() && spec_.unknown != "occupied" && spec_.unknown != "free") {
      reader_.fail(
          *unknown, "map.unknown",
          "expected occupied or free (OctoMap unknown space), got '" + spec_.unknown + "'");
    }
  }
  if (const YAML::Node* rule = reader_.value_of(map, "voxelization")) {
    reader_.string(map, "voxelization", spec_.voxelization);
    if (!reader_.failed() && spec_.voxelization != "cell" && spec_.voxelization != "centre") {
      reader_.fail(*rule, "map.voxelization",
                   "expected cell (a node is occupied when its cell meets an obstacle, the "
                   "default) or centre (when its centre is inside one), got '" +
                       spec_.voxelization + "'");
    }
  }
  if (map.has("bounds")) {
    const Fields bounds = reader_.map(map, "bounds", {"min", "max", "min_lat_lon", "max_lat_lon"});
    if (reader_.failed()) return;
    spec_.bounds_node = bounds.node();
    const bool xy = bounds.has("min") || bounds.has("max");
    const bool ll = bounds.has("min_lat_lon") || bounds.has("max_lat_lon");
    if (xy == ll) {
      reader_.fail(bounds.node(), "map.bounds",
                   "expected either {min: [x, y], max: [x, y]} in the map's CRS or "
                   "{min_lat_lon: [lat, lon], max_lat_lon: [lat, lon]}, not both or neither");
      return;
    }
    const char* lo = xy ? "min" : "min_lat_lon";
    const char* hi = xy ? "max" : "max_lat_lon";
    reader_.require(bounds, lo);
    reader_.require(bounds, hi);
    const auto a = read_pair(reader_, bounds, lo, "");
    const auto b = read_pair(reader_, bounds, hi, "");
    if (reader_.failed() || !a || !b) return;
    if (ll && (!valid_lat_lon(*a) || !valid_lat_lon(*b))) {
      reader_.fail(bounds.node(), "map.bounds",
                   "expected latitudes in [-90, 90] and longitudes in [-180, 180] (lat first), "
                   "got " +
                       pair_text(*a) + " and " + pair_text(*b));
      return;
    }
    if (a->x() >= b->x() || a->y() >= b->y()) {
      reader_.fail(*bounds.find(hi), bounds.path_of(hi),
                   std::string("expected ") + hi + " greater than " + lo + " on both axes, got " +
                       lo + " = " + pair_text(*a) + ", " + hi + " = " + pair_text(*b));
      return;
    }
    if (xy) {
      spec_.bounds_min = a;
      spec_.bounds_max = b;
    } else {
      spec_.bounds_min_lat_lon = a;
      spec_.bounds_max_lat_lon = b;
    }
  }
}

std::optional<CityScenarioReader::Height> CityScenarioReader::read_height(const Fields& parent,
                                                                          const char* key) {
  if (!parent.has(key)) return std::nullopt;
  const Fields f = reader_.map(parent, key, {"agl", "amsl"});
  if (reader_.failed()) return std::nullopt;
  if (f.has("agl") == f.has("amsl")) {
    reader_.fail(f.node(), parent.path_of(key),
                 "expected exactly one of agl (above the ground) or amsl (above mean sea "
                 "level), e.g. {agl: 40}");
    return std::nullopt;
  }
  Height h;
  h.node = f.node();
  h.path = parent.path_of(key);
  h.agl = f.has("agl");
  reader_.number(f, h.agl ? "agl" : "amsl", kAnyFinite, h.value);
  if (reader_.failed()) return std::nullopt;
  return h;
}

void CityScenarioReader::read_limits(const Fields& top) {
  if (!top.has("limits")) return;
  const Fields limits = reader_.map(top, "limits", {"ceiling", "floor", "no_fly"});
  if (reader_.failed()) return;
  limits_node_ = limits.node();
  ceiling_ = read_height(limits, "ceiling");
  floor_ = read_height(limits, "floor");
  const YAML::Node* list = reader_.value_of(limits, "no_fly");
  if (list == nullptr || !reader_.expect_list(*list, "limits.no_fly",
                                              "no-fly volumes ({polygon_lat_lon: [[lat, lon], "
                                              "...], z_agl: [lo, hi]})",
                                              limits.find_key("no_fly"))) {
    return;
  }
  std::size_t index = 0;
  for (const YAML::Node& item : *list) {
    const std::string path = "limits.no_fly[" + std::to_string(index++) + "]";
    const Fields zone =
        reader_.map(item, path, {"name", "polygon_lat_lon", "polygon", "z_agl", "z_amsl"});
    if (reader_.failed()) return;
    Zone z;
    z.node = item;
    z.path = path;
    if (zone.has("polygon_lat_lon") == zone.has("polygon")) {
      reader_.fail(item, path,
                   "expected exactly one of polygon_lat_lon ([[lat, lon], ...], WGS84) or "
                   "polygon ([[x, y], ...], the map's CRS)");
      return;
    }
    if (zone.has("z_agl") == zone.has("z_amsl")) {
      reader_.fail(item, path,
                   "expected exactly one height range: z_agl: [lo, hi] (above the ground) or "
                   "z_amsl: [lo, hi] (above mean sea level)");
      return;
    }
    std::string name;
    reader_.string(zone, "name", name);
    z.lat_lon = zone.has("polygon_lat_lon");
    const char* key = z.lat_lon ? "polygon_lat_lon" : "polygon";
    const YAML::Node* points = reader_.value_of(zone, key);
    if (!reader_.expect_list(*points, zone.path_of(key), "points", zone.find_key(key))) return;
    if (points->size() < 3) {
      reader_.fail(*points, zone.path_of(key),
                   "a polygon needs at least 3 points, got " + std::to_string(points->size()));
      return;
    }
    std::size_t p_index = 0;
    for (const YAML::Node& p : *points) {
      std::array<double, 2> v{};
      const std::string p_path = zone.path_of(key) + "[" + std::to_string(p_index++) + "]";
      if (!reader_.numbers_node(p, p_path, kAnyFinite, v.data(), 2)) return;
      if (z.lat_lon && !valid_lat_lon(Vec2(v[0], v[1]))) {
        reader_.fail(p, p_path,
                     "expected [lat, lon] with a latitude in [-90, 90] and a longitude in "
                     "[-180, 180], got " +
                         pair_text(Vec2(v[0], v[1])));
        return;
      }
      z.points.emplace_back(v[0], v[1]);
    }
    if (z.points.size() >= 3 && z.points.front() == z.points.back()) z.points.pop_back();
    if (z.points.size() < 3 || std::abs(twice_area(z.points)) <= 0.0) {
      reader_.fail(*points, zone.path_of(key),
                   "the polygon encloses no area (fewer than 3 distinct points, or all on one "
                   "line)");
      return;
    }
    const char* range_key = zone.has("z_agl") ? "z_agl" : "z_amsl";
    std::array<double, 2> range{};
    reader_.numbers(zone, range_key, kAnyFinite, range);
    if (reader_.failed()) return;
    if (range[0] >= range[1]) {
      reader_.fail(*zone.find(range_key), zone.path_of(range_key),
                   "expected [lo, hi] with lo < hi, got [" + number(range[0]) + ", " +
                       number(range[1]) + "]");
      return;
    }
    const bool agl = std::string_view(range_key) == "z_agl";
    z.bottom = {*zone.find(range_key), zone.path_of(range_key), range[0], agl};
    z.top = {*zone.find(range_key), zone.path_of(range_key), range[1], agl};
    zones_.push_back(std::move(z));
  }
}

bool CityScenarioReader::read_endpoint(const Fields& top, const char* key) {
  const YAML::Node* node = top.find(key);
  if (node == nullptr || !node->IsMap()) return false;
  const Fields f = reader_.map(top, key, {"lat", "lon", "x", "y", "agl", "amsl"});
  if (reader_.failed()) return true;
  Endpoint e;
  e.node = *node;
  e.path = key;
  const bool ll = f.has("lat") || f.has("lon");
  const bool xy = f.has("x") || f.has("y");
  if (ll == xy || f.has("agl") == f.has("amsl")) {
    reader_.fail(*node, key,
                 "expected {lat, lon} (WGS84 degrees) or {x, y} (the map's CRS), and exactly one "
                 "of agl (above the ground) or amsl (above mean sea level), e.g. {lat: 51.9041, "
                 "lon: 4.4492, agl: 15}");
    return true;
  }
  for (const char* k : ll ? std::array{"lat", "lon"} : std::array{"x", "y"}) {
    reader_.require(f, k);
  }
  constexpr yaml::Bound kLatitude{-90.0, 90.0, false, false, "in [-90, 90]"};
  constexpr yaml::Bound kLongitude{-180.0, 180.0, false, false, "in [-180, 180]"};
  Vec2 v = Vec2::Zero();
  reader_.number(f, ll ? "lat" : "x", ll ? kLatitude : kAnyFinite, v.x());
  reader_.number(f, ll ? "lon" : "y", ll ? kLongitude : kAnyFinite, v.y());
  e.agl = f.has("agl");
  reader_.number(f, e.agl ? "agl" : "amsl", kAnyFinite, e.height);
  if (reader_.failed()) return true;
  (ll ? e.lat_lon : e.xy) = v;
  (std::string_view(key) == "start" ? start_ : goal_) = std::move(e);
  return true;
}

void CityScenarioReader::finish(Scenario& s) {
  if (reader_.failed()) return;
  if (city_) {
    resolve_city(s);
  } else {
    resolve_box_world(s);
  }
}

void CityScenarioReader::resolve_box_world(Scenario& s) {
  for (const std::optional<Endpoint>* e : {&start_, &goal_}) {
    if (*e && (*e)->lat_lon) {
      reader_.fail((*e)->node, (*e)->path,
                   "lat/lon needs a georeferenced map (map.source with a CRS); this map is in "
                   "local metres: write [x, y, z] or {x, y, agl}");
      return;
    }
  }
  for (const Zone& z : zones_) {
    if (z.lat_lon) {
      reader_.fail(z.node, z.path,
                   "polygon_lat_lon needs a georeferenced map (map.source with a CRS); this map "
                   "is in local metres: write polygon: [[x, y], ...]");
      return;
    }
  }
  resolve_endpoints_and_limits(s, nullptr);
}

// Puts endpoints and limits into the local frame: source-CRS and lat/lon points through the
// frame, agl through the terrain (the city map's, or the box world's flat terrain), amsl as a
// height in the map's datum.
bool CityScenarioReader::resolve_endpoints_and_limits(Scenario& s, const OccupancyMap* city_map) {
  const geo::GeoFrame* frame = s.city && s.city->frame ? s.city->frame.get() : nullptr;
  const double origin_z = s.georeference ? s.georeference->origin_crs.z() : 0.0;
  const std::string datum = s.city ? s.city->height_datum : "";
  auto to_local_xy = [&](const Vec2& v, bool lat_lon, const YAML::Node& node,
                         const std::string& path) -> std::optional<Vec2> {
    if (frame == nullptr && lat_lon) {
      reader_.fail(node, path,
                   "lat/lon needs a georeferenced map, but this map has no CRS: state map.crs, "
                   "or write {x, y, agl}");
      return std::nullopt;
    }
    if (frame == nullptr) {
      if (s.city) return Vec2(v - s.city->origin_source.head<2>());
      return v;
    }
    const Result<Vec3> local = lat_lon ? frame->lat_lon_to_local(v, origin_z)
                                       : frame->crs_to_local({v.x(), v.y(), origin_z});
    if (!local) {
      reader_.fail(node, path, local.error().message);
      return std::nullopt;
    }
    return local->head<2>();
  };
  auto terrain_at = [&](const Vec2& xy) -> std::optional<double> {
    if (city_map != nullptr) {
      const LatticeGeometry& g = city_map->geometry();
      const NodeIndex n = g.nearest_unclamped({xy.x(), xy.y(), g.origin.z()});
      const double t = city_map->terrain_elevation(std::clamp(n.i, 0, g.size.i - 1),
                                                   std::clamp(n.j, 0, g.size.j - 1));
      return std::isfinite(t) ? t : g.origin.z();
    }
    return s.terrain_elevation;
  };
  auto amsl_allowed = [&](const YAML::Node& node, const std::string& path) {
    if (!s.city || (datum != "ground" && datum != "unstated")) return true;
    reader_.fail(node, path,
                 datum == "ground"
                     ? "amsl needs the ground's height above sea level, which this map does not "
                       "have (OSM): use agl, or state map.ground_amsl"
                     : "amsl needs the map's height datum, which neither its CRS nor the "
                       "scenario states: use agl, or state map.height_datum");
    return false;
  };
  for (auto [e, target, mark] :
       {std::tuple{&start_, &s.start, &s.start_mark}, std::tuple{&goal_, &s.goal, &s.goal_mark}}) {
    if (!*e) continue;
    const Endpoint& ep = **e;
    const YAML::Mark m = ep.node.Mark();
    if (!m.is_null()) *mark = {m.line + 1, m.column + 1};
    const auto xy =
        to_local_xy(ep.lat_lon ? *ep.lat_lon : *ep.xy, ep.lat_lon.has_value(), ep.node, ep.path);
    if (!xy) return false;
    double z = 0.0;
    if (ep.agl) {
      const auto t = terrain_at(*xy);
      if (!t) {
        reader_.fail(ep.node, ep.path, "agl needs terrain, but the scenario has terrain: none");
        return false;
      }
      z = *t + ep.height;
    } else {
      if (!amsl_allowed(ep.node, ep.path)) return false;
      z = ep.height - origin_z;
    }
    *target = Vec3(xy->x(), xy->y(), z);
  }
  auto limit = [&](const Height& h) -> std::optional<HeightLimit> {
    if (h.agl) {
      if (city_map == nullptr && !s.terrain_elevation) {
        reader_.fail(h.node, h.path, "agl needs terrain, but the scenario has terrain: none");
        return std::nullopt;
      }
      if (city_map == nullptr) return HeightLimit{*s.terrain_elevation + h.value, false};
      return HeightLimit{h.value, true};
    }
    if (!amsl_allowed(h.node, h.path)) return std::nullopt;
    return HeightLimit{h.value - origin_z, false};
  };
  if (ceiling_) {
    s.limits.ceiling = limit(*ceiling_);
    if (!s.limits.ceiling) return false;
  }
  if (floor_) {
    s.limits.floor = limit(*floor_);
    if (!s.limits.floor) return false;
  }
  for (const Zone& z : zones_) {
    NoFlyZone zone;
    for (const Vec2& p : z.points) {
      const auto xy = to_local_xy(p, z.lat_lon, z.node, z.path);
      if (!xy) return false;
      zone.polygon.push_back(*xy);
    }
    const auto bottom = limit(z.bottom);
    const auto top = limit(z.top);
    if (!bottom || !top) return false;
    zone.bottom = *bottom;
    zone.top = *top;
    s.limits.no_fly.push_back(std::move(zone));
  }
  return true;
}

namespace {

std::string format_by_extension(const std::string& path) {
  auto ends_with = [&](std::string_view suffix) {
    return path.size() >= suffix.size() &&
           std::equal(suffix.rbegin(), suffix.rend(), path.rbegin(), [](char a, char b) {
             return a == std::tolower(static_cast<unsigned char>(b));
           });
  };
  if (ends_with(".jsonl") || ends_with(".city.jsonl")) return "cityjsonseq";
  if (ends_with(".json")) return "cityjson";
  if (ends_with(".osm") || ends_with(".osm.bz2") || ends_with(".osm.gz") || ends_with(".pbf")) {
    return "osm";
  }
  if (ends_with(".bt") || ends_with(".ot")) return "octomap";
  return "";
}

std::string box_text(const Vec2& lo, const Vec2& hi) {
  return "[" + number(lo.x()) + ", " + number(lo.y()) + "] to [" + number(hi.x()) + ", " +
         number(hi.y()) + "]";
}

// The readers of the city module, by format.
Result<city::CityModel> read_city_model(const std::string& path, const std::string& format,
                                        const std::string& lod,
                                        const city::OsmReadOptions& osm_options,
                                        city::OsmReadStats& osm_stats) {
  if (format == "osm") return city::read_osm(path, osm_options, &osm_stats);
  city::CityReadOptions options;
  if (!lod.empty()) options.lod = lod;
  const bool seq_by_name = path.size() >= 6 && path.compare(path.size() - 6, 6, ".jsonl") == 0;
  if ((format == "cityjsonseq") == seq_by_name) return city::read_cityjson(path, options);
  // A format stated against the extension: read the text and parse it as stated.
  const Result<std::string> text =
      read_regular_file(path, std::size_t(options.max_file_bytes), "a CityJSON file");
  if (!text) return text.error();
  return format == "cityjsonseq" ? city::parse_cityjson_seq(*text, path, options)
                                 : city::parse_cityjson(*text, path, options);
}

}  // namespace

void CityScenarioReader::resolve_city(Scenario& s) {
  namespace fs = std::filesystem;
  auto city = std::make_shared<CityMap>();
  // The source, relative to the scenario file.
  fs::path source = spec_.source;
  if (source.is_relative() && scenario_source_ != "<string>") {
    source = fs::path(scenario_source_).parent_path() / source;
  }
  city->source_file = source.lexically_normal().string();
  city->format = spec_.format.empty() ? format_by_extension(spec_.source) : spec_.format;
  if (city->format.empty()) {
    reader_.fail(spec_.source_node, "map.source",
                 "cannot tell the format of '" + spec_.source +
                     "' from its extension (.json, .jsonl, .osm, .osm.bz2, .pbf, .bt, .ot): state "
                     "map.format");
    return;
  }
  const bool osm = city->format == "osm";
  const bool octomap = city->format == "octomap";
  const bool has_bounds = spec_.bounds_min || spec_.bounds_min_lat_lon;
  const YAML::Node& bounds_or_map = has_bounds ? spec_.bounds_node : map_node_;
  const std::string bounds_path = has_bounds ? "map.bounds" : "map";

  // The CRS: the scenario's overrides the file's.
  std::shared_ptr<const geo::CrsConverter> crs;
  if (!spec_.crs.empty()) {
    Result<geo::CrsConverter> c = geo::CrsConverter::create(spec_.crs);
    if (!c) {
      reader_.fail(spec_.crs_node, "map.crs", c.error().message);
      return;
    }
    if (osm && !c->info().geographic) {
      reader_.fail(spec_.crs_node, "map.crs",
                   "OpenStreetMap coordinates are WGS84 longitude/latitude (EPSG:4326), not " +
                       spec_.crs + ": remove map.crs or write EPSG:4326");
      return;
    }
    crs = std::make_shared<const geo::CrsConverter>(std::move(*c));
    city->crs_origin = "map.crs";
  }

  // Read the source.
  std::optional<city::OctomapTree> tree;
  city::OsmReadStats osm_stats;
  if (octomap) {
    Result<city::OctomapTree> t = city::OctomapTree::read(city->source_file);
    if (!t) {
      reader_.fail(spec_.source_node, "map.source", t.error().message);
      return;
    }
    tree.emplace(std::move(*t));
    city->model.source_file = city->source_file;
    city->model.format = "octomap";
    city->model.box = tree->box();
    city->notes["octree nodes"] = static_cast<long long>(tree->node_count());
    city->notes["octree leaves"] = static_cast<long long>(tree->leaf_count());
  } else {
    city::OsmReadOptions osm_options;
    osm_options.default_building_height_m = spec_.default_building_height;
    osm_options.level_height_m = spec_.level_height;
    osm_options.ground_z = spec_.ground_amsl.value_or(0.0);
    Result<city::CityModel> model =
        read_city_model(city->source_file, city->format, spec_.lod, osm_options, osm_stats);
    if (!model) {
      reader_.fail(spec_.source_node, "map.source", model.error().message);
      return;
    }
    city->model = std::move(*model);
  }
  if (!crs && city->model.crs && !octomap) {
    Result<geo::CrsConverter> c = geo::CrsConverter::create(*city->model.crs);
    if (!c) {
      reader_.fail(spec_.source_node, "map.source",
                   city->source_file + ": the file's CRS cannot be used (" + c.error().message +
                       "); state the right one in map.crs");
      return;
    }
    crs = std::make_shared<const geo::CrsConverter>(std::move(*c));
    city->crs_origin = "the file";
  }
  if (!crs && !octomap) {
    reader_.fail(map_node_, "map.crs",
                 city->source_file +
                     " states no CRS: add map.crs (e.g. EPSG:7415 for RD New + NAP heights, "
                     "EPSG:28992 for RD New alone, EPSG:32632 for UTM zone 32N)");
    return;
  }
  if (!crs) city->crs_origin = "none";
  if (crs) city->crs = crs->info().name;
  const bool geographic = crs && crs->info().geographic;

  // Bounds in source units (x, y).
  if (city->model.box.empty) {
    reader_.fail(spec_.source_node, "map.source", city->source_file + ": holds no geometry");
    return;
  }
  Vec2 lo = city->model.box.min.head<2>();
  Vec2 hi = city->model.box.max.head<2>();
  if (spec_.bounds_min) {
    lo = *spec_.bounds_min;
    hi = *spec_.bounds_max;
  } else if (spec_.bounds_min_lat_lon) {
    if (!crs) {
      reader_.fail(spec_.bounds_node, "map.bounds",
                   "min_lat_lon/max_lat_lon need a georeferenced map: state map.crs");
      return;
    }
    const Vec2 a = *spec_.bounds_min_lat_lon;
    const Vec2 b = *spec_.bounds_max_lat_lon;
    city::CityBox box;
    for (const Vec2& corner : {a, b, Vec2(a.x(), b.y()), Vec2(b.x(), a.y())}) {
      const Result<Vec2> xy = crs->from_lat_lon(corner);
      if (!xy) {
        reader_.fail(spec_.bounds_node, "map.bounds", xy.error().message);
        return;
      }
      box.add({xy->x(), xy->y(), 0.0});
    }
    lo = box.min.head<2>();
    hi = box.max.head<2>();
  }
  const city::PlanarBounds cut{lo, hi};
  const Vec2 data_lo = city->model.box.min.head<2>();
  const Vec2 data_hi = city->model.box.max.head<2>();
  if (!cut.intersects(city->model.box)) {
    reader_.fail(bounds_or_map, bounds_path,
                 "the bounds " + box_text(lo, hi) + " do not overlap the data of " +
                     city->source_file + ", which spans " + box_text(data_lo, data_hi) +
                     (crs ? " (" + crs->info().name + ")" : std::string()));
    return;
  }
  if (!octomap) {
    std::vector<city::CityObject> kept;
    for (city::CityObject& object : city->model.objects) {
      if (cut.intersects(city::object_box(object))) {
        kept.push_back(std::move(object));
      } else {
        ++city->model.objects_outside_bounds;
        auto uncount = [](std::map<std::string, int>& counts, const std::string& key) {
          auto it = counts.find(key);
          if (it != counts.end() && --it->second <= 0) counts.erase(it);
        };
        uncount(city->model.count_by_type, object.type);
        uncount(city->model.count_by_height_source, object.height_source);
        uncount(city->model.count_by_ground_source,
                std::string(city::to_string(object.ground_source)));
      }
    }
    city->model.objects = std::move(kept);
    if (city->model.objects.empty()) {
      reader_.fail(
          bounds_or_map, bounds_path,
          "no object of " + city->source_file + " lies inside the bounds " + box_text(lo, hi));
      return;
    }
    city::update_box(city->model);
  }

  // The lowest ground in bounds, and the lattice top.
  double lowest = HUGE_VAL;
  for (const city::CityObject& object : city->model.objects) {
    if (object.ground_z) lowest = std::min(lowest, *object.ground_z);
  }
  if (!std::isfinite(lowest)) lowest = city->model.box.min.z();
  if (osm) lowest = spec_.ground_amsl.value_or(0.0);
  const double top = city->model.box.max.z();
  const Vec3& r = spec_.resolution;
  const double height = spec_.height.value_or(std::max(top - lowest, 0.0) + 2.0 * r.z());

  // The local frame at the min corner on the lowest ground.
  const Vec3 origin_source(lo.x(), lo.y(), lowest);
  city->origin_source = origin_source;
  if (!spec_.height_datum.empty()) {
    city->height_datum = spec_.height_datum;
  } else if (osm) {
    city->height_datum = spec_.ground_amsl ? "MSL" : "ground";
  } else if (crs && crs->info().has_vertical) {
    city->height_datum = crs->info().vertical_datum;
  } else {
    city->height_datum = "unstated";
  }
  Vec2 extent = hi - lo;
  if (crs) {
    Result<geo::GeoFrame> frame = geo::GeoFrame::create(crs, origin_source, city->height_datum);
    if (!frame) {
      reader_.fail(bounds_or_map, bounds_path, frame.error().message);
      return;
    }
    city->frame = std::make_shared<const geo::GeoFrame>(std::move(*frame));
    if (geographic) {
      extent = Vec2::Zero();
      for (const Vec2& corner : {hi, Vec2(lo.x(), hi.y()), Vec2(hi.x(), lo.y())}) {
        const Result<Vec3> local = city->frame->crs_to_local({corner.x(), corner.y(), lowest});
        if (!local) {
          reader_.fail(bounds_or_map, bounds_path, local.error().message);
          return;
        }
        extent = extent.cwiseMax(local->head<2>());
      }
    }
  }
  LatticeGeometry g;
  g.origin = Vec3::Zero();
  g.resolution = r;
  const std::array<double, 3> extents = {extent.x(), extent.y(), height};
  std::array<double, 3> counts{};
  for (std::size_t a = 0; a < 3; ++a) {
    counts[a] = std::floor(extents[a] / r[int(a)] + 1e-9) + 1.0;
  }
  const double nodes = counts[0] * counts[1] * counts[2];
  const double limit =
      double(std::min<std::size_t>(max_nodes_, std::numeric_limits<NodeId>::max()));
  if (!(nodes <= limit)) {
    reader_.fail(bounds_or_map, bounds_path,
                 "the bounds (" + number(extents[0]) + " m x " + number(extents[1]) +
                     " m), height " + number(height) + " m and resolution [" + number(r.x()) +
                     ", " + number(r.y()) + ", " + number(r.z()) + "] make " + number(counts[0]) +
                     " x " + number(counts[1]) + " x " + number(counts[2]) + " = " + number(nodes) +
                     " nodes, more than the limit of " + number(limit) +
                     " (planning it would need about " +
                     format_bytes(nodes * double(kApproxBytesPerNode)) +
                     " of memory); use a coarser resolution, smaller bounds or a lower height, or "
                     "raise the node limit (--max-nodes)");
    return;
  }
  g.size = {int(counts[0]), int(counts[1]), int(counts[2])};

  // Into the local frame, and onto the lattice.
  if (octomap) {
    city::OctomapResampleOptions options;
    options.occupancy_threshold = spec_.occupancy_threshold;
    options.unknown_is_occupied = spec_.unknown == "occupied";
    options.stop = stop_;
    std::map<std::string, long long> resampled;
    city->map = tree->resample(g, origin_source, options, &resampled);
    // The resampling is conservative by cells (octomap_reader.h): the safety tests keep off them.
    city->map.set_occupied_cell_half_extent(0.5 * g.resolution);
    for (const auto& [k, v] : resampled) city->notes["nodes " + k] = v;
    city::translate(city->model, -origin_source);
  } else {
    if (geographic) {
      bool failed = false;
      std::string problem;
      city::transform(city->model, [&](const Vec3& p) {
        const Result<Vec3> local = city->frame->crs_to_local(p);
        if (!local) {
          if (!failed) problem = local.error().message;
          failed = true;
          return p;
        }
        return *local;
      });
      if (failed) {
        reader_.fail(spec_.source_node, "map.source", city->source_file + ": " + problem);
        return;
      }
      // OSM's ground is flat by definition (osm_reader.h): keep it at the local 0 rather than
      // at the ENU frame's curvature drop (millimetres), so that the ground layer is ground.
      if (osm) {
        for (city::CityObject& object : city->model.objects) {
          if (object.ground_z) object.ground_z = 0.0;
        }
      }
    } else {
      city::translate(city->model, -origin_source);
    }
    city->map = OccupancyMap(g);
    city::VoxelizeOptions options;
    options.default_ground_z = 0.0;  // the lowest ground in bounds
    options.rule =
        spec_.voxelization == "centre" ? city::VoxelRule::kCentre : city::VoxelRule::kCell;
    options.stop = stop_;
    const Result<city::VoxelizeReport> report = city::voxelize(city->model, city->map, options);
    if (!report) {
      reader_.fail(bounds_or_map, bounds_path, city->source_file + ": " + report.error().message);
      return;
    }
    city->notes["columns with terrain from ground surfaces"] =
        static_cast<long long>(report->columns_ground_surface);
    city->notes["columns with terrain from a building's ground"] =
        static_cast<long long>(report->columns_ground_building);
    city->notes["columns with terrain from the nearest column"] =
        static_cast<long long>(report->columns_ground_nearest);
    city->notes["columns with the default terrain"] =
        static_cast<long long>(report->columns_ground_default);
    city->notes["open solid columns filled"] = static_cast<long long>(report->open_columns);
    if (options.rule == city::VoxelRule::kCell) {
      city->notes["object nodes added by the cell rule"] =
          static_cast<long long>(report->cell_only_nodes);
    }
    city->notes["objects in the lattice"] = static_cast<long long>(report->objects_in_lattice);
  }
  if (osm) {
    city->notes["osm buildings not closed"] = osm_stats.buildings_not_closed;
    city->notes["osm areas failed"] = osm_stats.areas_failed;
    city->notes["osm outlines refused by the area assembler, extruded as drawn"] =
        osm_stats.outlines_as_drawn;
    city->notes["osm incomplete relations"] = osm_stats.incomplete_relations;
    city->notes["osm ways cut by the extract"] = osm_stats.ways_with_missing_nodes;
    city->notes["osm unparsable heights"] = osm_stats.height_unparsable;
  }
  s.lattice = g;
  s.terrain_elevation = std::nullopt;  // the city map's own terrain
  if (city->frame) s.georeference = city->frame->georeference();
  s.city = city;
  resolve_endpoints_and_limits(s, &city->map);
}

}  // namespace city_keys
}  // namespace corridor
