#include "corridor/city/cityjson.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "corridor/core/text.h"
#include "corridor/core/files.h"
#include "shell_check.h"

namespace corridor::city {

namespace {

using json = nlohmann::json;

// Coordinates beyond this (metres, or degrees) are no place on Earth in any CRS corridor reads.
constexpr double kMaxCoordinate = 1e8;
// A shell may leave this share of its xy outline unmatched (small defects of real data).
constexpr double kMaxUnmatchedShare = 0.05;
// Beyond this share a shell is refused as not closed (a shell with its roof missing has 1).
constexpr double kMaxRepairableShare = 0.5;

// Thrown inside the reader only, caught by the parse_* entry points: one message, no unwinding
// bookkeeping at every level of the nested boundaries.
struct Refusal {
  std::string message;
};

[[noreturn]] void refuse(std::string message) { throw Refusal{std::move(message)}; }

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Where a message points: "FILE: " or "FILE:LINE: ", then "object ID: ".
struct Place {
  std::string prefix;
  [[noreturn]] void fail(const std::string& what) const { refuse(prefix + what); }
  [[noreturn]] void fail_object(const std::string& id, const std::string& what) const {
    refuse(prefix + "object " + id + ": " + what);
  }
};

const json& member(const json& obj, const char* key, const Place& place, const std::string& in) {
  const auto it = obj.find(key);
  if (it == obj.end()) place.fail(in + "missing key \"" + key + "\"");
  return *it;
}

std::string type_name(const json& v) { return v.type_name(); }

// Nesting checked before parsing, so that a hostile file cannot make the parser (or the
// destructor of its result) recurse without bound.
void check_nesting(std::string_view text, int max_depth, const Place& place) {
  if (const std::size_t at = json_nesting_beyond(text, max_depth); at != std::string_view::npos) {
    place.fail("nesting deeper than " + std::to_string(max_depth) + " levels at byte " +
               std::to_string(at) + " (CityJSON needs 7)");
  }
}

json parse_json(std::string_view text, const Place& place) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    place.fail(std::string("not valid JSON: ") + e.what());
  }
}

struct Transform {
  Vec3 scale = Vec3::Ones();
  Vec3 translate = Vec3::Zero();
  bool present = false;
};

Vec3 read_triple(const json& v, const Place& place, const std::string& what) {
  if (!v.is_array() || v.size() != 3) place.fail(what + " must be an array of 3 numbers");
  Vec3 out;
  for (int a = 0; a < 3; ++a) {
    const json& x = v[std::size_t(a)];
    if (!x.is_number()) place.fail(what + " must be an array of 3 numbers, not " + type_name(x));
    out[a] = x.get<double>();
    if (!std::isfinite(out[a]) || std::abs(out[a]) > kMaxCoordinate) {
      place.fail(what + " has a non-finite or huge value " + number_text(out[a]));
    }
  }
  return out;
}

Transform read_transform(const json& root, const std::string& version, const Place& place) {
  Transform t;
  const auto it = root.find("transform");
  if (it == root.end()) {
    if (version != "1.0") place.fail("missing key \"transform\" (required from CityJSON 1.1 on)");
    return t;
  }
  if (!it->is_object()) place.fail("\"transform\" must be an object");
  t.scale = read_triple(member(*it, "scale", place, "transform: "), place, "transform.scale");
  t.translate =
      read_triple(member(*it, "translate", place, "transform: "), place, "transform.translate");
  for (int a = 0; a < 3; ++a) {
    if (t.scale[a] == 0.0) {
      place.fail("transform.scale[" + std::to_string(a) + "] is 0: every vertex would collapse");
    }
  }
  t.present = true;
  return t;
}

std::vector<Vec3> read_vertices(const json& root, const Transform& t, const Place& place) {
  const json& v = member(root, "vertices", place, "");
  if (!v.is_array()) place.fail("\"vertices\" must be an array, not " + type_name(v));
  std::vector<Vec3> out;
  out.reserve(v.size());
  for (std::size_t n = 0; n < v.size(); ++n) {
    const json& p = v[n];
    if (!p.is_array() || p.size() != 3) {
      place.fail("vertex " + std::to_string(n) + " must be an array of 3 numbers");
    }
    Vec3 q;
    for (int a = 0; a < 3; ++a) {
      const json& x = p[std::size_t(a)];
      if (t.present ? !x.is_number_integer() : !x.is_number()) {
        place.fail("vertex " + std::to_string(n) + ": coordinates must be " +
                   (t.present ? "integers (the file has a transform)" : "numbers") + ", not " +
                   (x.is_number() ? "a fraction" : type_name(x)));
      }
      q[a] = x.get<double>() * t.scale[a] + t.translate[a];
      if (!std::isfinite(q[a]) || std::abs(q[a]) > kMaxCoordinate) {
        place.fail("vertex " + std::to_string(n) + " has a non-finite or huge coordinate " +
                   number_text(q[a]));
      }
    }
    out.push_back(q);
  }
  return out;
}

std::string read_version(const json& root, const Place& place) {
  const json& v = member(root, "version", place, "");
  if (!v.is_string()) place.fail("\"version\" must be a string, not " + type_name(v));
  const std::string s = v.get<std::string>();
  for (const char* known : {"1.0", "1.1", "2.0"}) {
    if (s == known || s.rfind(std::string(known) + ".", 0) == 0) return known;
  }
  place.fail("CityJSON version \"" + s + "\" is not one corridor reads (1.0, 1.1, 2.0)");
}

std::optional<std::string> read_crs(const json& root, std::string& as_written, const Place& place) {
  const auto m = root.find("metadata");
  if (m == root.end()) return std::nullopt;
  if (!m->is_object()) place.fail("\"metadata\" must be an object");
  const auto r = m->find("referenceSystem");
  if (r == m->end() || r->is_null()) return std::nullopt;
  if (!r->is_string()) place.fail("metadata.referenceSystem must be a string");
  as_written = r->get<std::string>();
  std::optional<std::string> crs = parse_crs_reference(as_written);
  if (!crs) {
    place.fail("metadata.referenceSystem \"" + as_written +
               "\" is not a CRS reference corridor reads (\"https://www.opengis.net/def/crs/"
               "EPSG/0/7415\", \"urn:ogc:def:crs:EPSG::7415\", \"EPSG:7415\")");
  }
  return crs;
}

std::string lod_text(const json& lod) {
  if (lod.is_string()) return lod.get<std::string>();
  if (lod.is_number_integer()) return std::to_string(lod.get<long long>());
  if (lod.is_number()) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, lod.get<double>());
    return std::string(buf, r.ptr);
  }
  return {};
}

double lod_value(const std::string& lod) {
  double v = -1.0;
  std::from_chars(lod.data(), lod.data() + lod.size(), v);
  return v;
}

bool is_building_type(const std::string& type) {
  return type == "Building" || type == "BuildingPart";
}

bool is_terrain_type(const std::string& type) {
  static const std::set<std::string> kTerrain = {
      "LandUse",   "Road",      "Railway",  "TransportSquare",
      "WaterBody", "TINRelief", "Waterway", "TransportationSquare"};
  return kTerrain.count(type) != 0;
}

SurfaceSemantic semantic_of(const std::string& type) {
  if (type == "RoofSurface") return SurfaceSemantic::kRoof;
  if (type == "WallSurface") return SurfaceSemantic::kWall;
  if (type == "GroundSurface") return SurfaceSemantic::kGround;
  return SurfaceSemantic::kOther;
}

// Reads one object's geometry (the ones at the chosen LoD) with its own vertex list.
class ObjectReader {
 public:
  ObjectReader(const std::vector<Vec3>& vertices, const Place& place, std::string id)
      : vertices_(vertices), place_(place), id_(std::move(id)) {}

  [[noreturn]] void fail(const std::string& what) const { place_.fail_object(id_, what); }

  // A ring: vertex indices, consecutive duplicates dropped; empty when degenerate.
  std::vector<Vec3> ring(const json& r, const std::string& where) const {
    if (!r.is_array()) fail(where + ": a ring must be an array of vertex indices");
    if (r.empty()) fail(where + ": empty ring");
    std::vector<Vec3> out;
    out.reserve(r.size());
    for (const json& i : r) {
      if (!i.is_number_integer()) {
        fail(where + ": vertex index must be an integer, not " + type_name(i));
      }
      const long long n = i.get<long long>();
      if (n < 0 || std::size_t(n) >= vertices_.size()) {
        fail(where + ": vertex index " + std::to_string(n) + " out of range (the file has " +
             std::to_string(vertices_.size()) + " vertices)");
      }
      const Vec3& p = vertices_[std::size_t(n)];
      if (out.empty() || out.back() != p) out.push_back(p);
    }
    while (out.size() > 1 && out.front() == out.back()) out.pop_back();
    if (out.size() < 3) out.clear();
    return out;
  }

  // A surface: [outer ring, inner rings...]. Degenerate (zero-area) surfaces are dropped.
  std::optional<CitySurface> surface(const json& s, SurfaceSemantic semantic,
                                     const std::string& where) const {
    if (!s.is_array()) fail(where + ": a surface must be an array of rings");
    if (s.empty()) fail(where + ": surface without rings");
    CitySurface out;
    out.semantic = semantic;
    out.outer = ring(s[0], where);
    if (out.outer.empty()) return std::nullopt;
    for (std::size_t r = 1; r < s.size(); ++r) {
      std::vector<Vec3> hole = ring(s[r], where);
      if (!hole.empty()) out.inner.push_back(std::move(hole));
    }
    return out;
  }

  static const json* semantic_values_at(const json* values, std::size_t n) {
    if (values == nullptr || !values->is_array() || n >= values->size()) return nullptr;
    return &(*values)[n];
  }

  SurfaceSemantic semantic_at(const json* value, const json* surfaces) const {
    if (value == nullptr || value->is_null() || surfaces == nullptr) {
      return SurfaceSemantic::kUnknown;
    }
    if (!value->is_number_integer()) fail("semantics.values must hold integers or null");
    const long long n = value->get<long long>();
    if (n < 0 || std::size_t(n) >= surfaces->size()) {
      fail("semantics value " + std::to_string(n) + " out of range (" +
           std::to_string(surfaces->size()) + " semantic surfaces)");
    }
    const json& s = (*surfaces)[std::size_t(n)];
    if (!s.is_object() || !s.contains("type") || !s["type"].is_string()) {
      fail("semantic surface " + std::to_string(n) + " has no \"type\" string");
    }
    return semantic_of(s["type"].get<std::string>());
  }

  // A list of surfaces (a shell, or a MultiSurface), with its semantics values.
  std::vector<CitySurface> surfaces(const json& list, const json* values, const json* sem,
                                    const std::string& where) const {
    if (!list.is_array()) fail(where + ": must be an array of surfaces");
    std::vector<CitySurface> out;
    out.reserve(list.size());
    for (std::size_t n = 0; n < list.size(); ++n) {
      std::optional<CitySurface> s =
          surface(list[n], semantic_at(semantic_values_at(values, n), sem),
                  where + " surface " + std::to_string(n));
      if (s) out.push_back(std::move(*s));
    }
    return out;
  }

  // A solid: [outer shell, inner shells...].
  CitySolid solid(const json& shells, const json* values, const json* sem,
                  const std::string& where) const {
    if (!shells.is_array()) fail(where + ": a solid must be an array of shells");
    if (shells.empty()) fail(where + ": empty solid (no shell)");
    CitySolid out;
    for (std::size_t n = 0; n < shells.size(); ++n) {
      const std::string at = where + " shell " + std::to_string(n);
      std::vector<CitySurface> shell = surfaces(shells[n], semantic_values_at(values, n), sem, at);
      if (shell.empty()) fail(at + ": empty shell (no surface with an area)");
      if (shell.size() < 3) {
        fail(at + ": a shell of " + std::to_string(shell.size()) +
             " surfaces cannot bound a volume (not closed)");
      }
      for (CitySurface& s : shell) out.surfaces.push_back(std::move(s));
    }
    return out;
  }

  const std::vector<Vec3>& vertices_;
  const Place& place_;
  std::string id_;
};

// Whether a shell is closed enough along vertical lines (see cityjson.h).
enum class Closure { kClosed, kRepairable, kOpen };
Closure closure_of(const detail::ShellClosure& c, bool building) {
  if (c.unmatched_fraction() <= kMaxUnmatchedShare) return Closure::kClosed;
  // LoD1 solids of IMGeo/BGT have roofs and walls but no floor: the voxelizer fills down to
  // the lowest vertex. Only for buildings, and only with walls (a tilted ground patch has none).
  if (building && !c.has_floor && c.has_walls) return Closure::kRepairable;
  // Real LoD2 data has shells with a roof face or a wall strip missing; the voxelizer fills
  // their open columns over the solid's full height. More than half unmatched is no solid.
  if (c.unmatched_fraction() <= kMaxRepairableShare) return Closure::kRepairable;
  return Closure::kOpen;
}

// An open surface list of a non-building object is a volume only when fully closed.
bool closed_volume(const std::vector<CitySurface>& surfaces) {
  return closure_of(detail::check_shell(surfaces), false) == Closure::kClosed;
}

std::string percent(double share) {
  std::ostringstream out;
  out.precision(3);
  out << 100.0 * share << " %";
  return out.str();
}

// What one CityObject contributes, before the model-wide pass (parents, bounds).
struct RawObject {
  CityObject object;
  std::vector<std::string> parents;
  std::optional<double> attribute_ground;
  bool has_geometry = false;
  bool lod_fallback = false;
};

std::optional<double> number_attribute(const json& attributes, const char* key) {
  const auto it = attributes.find(key);
  if (it == attributes.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate) return std::nullopt;
  return v;
}

struct ReaderState {
  const CityReadOptions& options;
  std::set<std::string> lods_present;
  std::set<std::string> ids;
  std::vector<RawObject> objects;
};

void read_geometry(const json& g, std::size_t index, const ObjectReader& reader, bool building,
                   RawObject& raw) {
  const std::string where = "geometry " + std::to_string(index);
  const std::string type = g["type"].get<std::string>();
  const json* sem = nullptr;
  const json* values = nullptr;
  if (const auto s = g.find("semantics"); s != g.end() && !s->is_null()) {
    if (!s->is_object()) reader.fail(where + ": \"semantics\" must be an object");
    const auto surf = s->find("surfaces");
    if (surf == s->end() || !surf->is_array()) {
      reader.fail(where + ": semantics without a \"surfaces\" array");
    }
    sem = &*surf;
    if (const auto v = s->find("values"); v != s->end() && !v->is_null()) values = &*v;
  }
  const json& boundaries =
      member(g, "boundaries", reader.place_, "object " + reader.id_ + ": " + where + ": ");
  if (!boundaries.is_array()) reader.fail(where + ": \"boundaries\" must be an array");
  const bool volumetric_lod = lod_value(raw.object.lod) >= 1.0;
  CityObject& o = raw.object;
  if (type == "Solid") {
    if (!volumetric_lod) return;
    o.solids.push_back(reader.solid(boundaries, values, sem, where));
  } else if (type == "MultiSolid" || type == "CompositeSolid") {
    if (!volumetric_lod) return;
    if (boundaries.empty()) reader.fail(where + ": empty " + type + " (no solid)");
    for (std::size_t n = 0; n < boundaries.size(); ++n) {
      o.solids.push_back(reader.solid(boundaries[n], ObjectReader::semantic_values_at(values, n),
                                      sem, where + " solid " + std::to_string(n)));
    }
  } else if (type == "MultiSurface" || type == "CompositeSurface") {
    std::vector<CitySurface> list = reader.surfaces(boundaries, values, sem, where);
    if (list.empty()) reader.fail(where + ": empty " + type + " (no surface with an area)");
    // A building's MultiSurface at LoD 1 or more must bound its volume (finish_object checks
    // it); any other object's is a volume when it is closed, else open surfaces.
    const bool volume = volumetric_lod && !is_terrain_type(o.type) &&
                        (building || (list.size() >= 3 && closed_volume(list)));
    if (volume) {
      o.solids.push_back(CitySolid{std::move(list)});
    } else {
      if (!volumetric_lod) o.flat_role = FlatRole::kOutline;
      for (CitySurface& s : list) o.flat_surfaces.push_back(std::move(s));
    }
  }
  // MultiPoint, MultiLineString, GeometryInstance: nothing an obstacle can be made of.
}

void read_object(const std::string& id, const json& obj, const std::vector<Vec3>& vertices,
                 const Place& place, ReaderState& state) {
  if (!obj.is_object()) place.fail_object(id, "must be a JSON object, not " + type_name(obj));
  if (!state.ids.insert(id).second) place.fail_object(id, "id used twice");
  const auto t = obj.find("type");
  if (t == obj.end() || !t->is_string()) place.fail_object(id, "missing \"type\" string");
  RawObject raw;
  CityObject& o = raw.object;
  o.id = id;
  o.type = t->get<std::string>();
  const bool building = is_building_type(o.type);
  o.label = building ? Label::kBuilding : Label::kOther;
  o.flat_role = building                  ? FlatRole::kOutline
                : is_terrain_type(o.type) ? FlatRole::kGround
                                          : FlatRole::kSheet;
  if (const auto p = obj.find("parents"); p != obj.end()) {
    if (!p->is_array()) place.fail_object(id, "\"parents\" must be an array of ids");
    for (const json& q : *p) {
      if (!q.is_string()) place.fail_object(id, "\"parents\" must be an array of ids");
      raw.parents.push_back(q.get<std::string>());
    }
    if (!raw.parents.empty()) o.parent_id = raw.parents.front();
  }
  if (const auto a = obj.find("attributes"); a != obj.end() && a->is_object()) {
    raw.attribute_ground = number_attribute(*a, "h_maaiveld");
    if (!raw.attribute_ground) raw.attribute_ground = number_attribute(*a, "b3_h_maaiveld");
    o.measured_height_m = number_attribute(*a, "measuredHeight");
    const std::optional<double> roof = number_attribute(*a, "b3_h_dak_max");
    if (roof && raw.attribute_ground) o.measured_height_m = *roof - *raw.attribute_ground;
  }
  const auto geometry = obj.find("geometry");
  if (geometry == obj.end() || geometry->is_null()) {
    state.objects.push_back(std::move(raw));
    return;
  }
  if (!geometry->is_array()) place.fail_object(id, "\"geometry\" must be an array");
  // Pick the LoD: the requested one if this object has it, else its highest.
  std::vector<std::string> lods(geometry->size());
  std::string best;
  bool has_requested = false;
  for (std::size_t n = 0; n < geometry->size(); ++n) {
    const json& g = (*geometry)[n];
    const std::string where = "geometry " + std::to_string(n);
    if (!g.is_object()) place.fail_object(id, where + " must be an object");
    const auto gt = g.find("type");
    if (gt == g.end() || !gt->is_string()) place.fail_object(id, where + ": missing \"type\"");
    if (gt->get<std::string>() == "GeometryInstance") continue;
    const auto lod = g.find("lod");
    if (lod == g.end()) place.fail_object(id, where + ": missing \"lod\"");
    lods[n] = lod_text(*lod);
    if (lods[n].empty() || lod_value(lods[n]) < 0.0) {
      place.fail_object(id, where + ": \"lod\" must be a LoD such as \"2.2\" or 2");
    }
    state.lods_present.insert(lods[n]);
    if (state.options.lod && *state.options.lod == lods[n]) has_requested = true;
    if (best.empty() || lod_value(lods[n]) > lod_value(best)) best = lods[n];
  }
  if (best.empty()) {
    state.objects.push_back(std::move(raw));
    return;
  }
  o.lod = has_requested ? *state.options.lod : best;
  raw.lod_fallback = state.options.lod.has_value() && !has_requested;
  raw.has_geometry = true;
  const ObjectReader reader(vertices, place, id);
  for (std::size_t n = 0; n < geometry->size(); ++n) {
    if (lods[n] == o.lod) read_geometry((*geometry)[n], n, reader, building, raw);
  }
  state.objects.push_back(std::move(raw));
}

void read_objects(const json& root, const std::vector<Vec3>& vertices, const Place& place,
                  ReaderState& state) {
  const json& objects = member(root, "CityObjects", place, "");
  if (!objects.is_object()) place.fail("\"CityObjects\" must be an object");
  for (const auto& [id, obj] : objects.items()) read_object(id, obj, vertices, place, state);
}

// The checks that need a whole object: shells closed, ground height; and the bounds cut.
// Returns whether one of its solids is open (repairable).
bool finish_object(RawObject& raw, const Place& place) {
  bool open_solid = false;
  CityObject& o = raw.object;
  const bool building = o.label == Label::kBuilding;
  // Shell closure: each solid as read may hold several shells; check the solid's surfaces as a
  // whole (inner shells are closed too, so their outlines cancel on their own).
  for (std::size_t n = 0; n < o.solids.size(); ++n) {
    const detail::ShellClosure c = detail::check_shell(o.solids[n].surfaces);
    const Closure closure = closure_of(c, building);
    if (closure == Closure::kClosed) continue;
    if (closure == Closure::kRepairable) {
      open_solid = true;
      continue;
    }
    place.fail_object(o.id, "LoD " + o.lod + " solid " + std::to_string(n) +
                                " is not closed: " + percent(c.unmatched_fraction()) +
                                " of its outline seen from above has no matching edge");
  }
  double ground_sum = 0.0;
  std::size_t ground_count = 0;
  double lowest = std::numeric_limits<double>::infinity();
  for (const CitySolid& s : o.solids) {
    for (const CitySurface& f : s.surfaces) {
      for (const Vec3& p : f.outer) {
        lowest = std::min(lowest, p.z());
        if (f.semantic == SurfaceSemantic::kGround) {
          ground_sum += p.z();
          ++ground_count;
        }
      }
    }
  }
  if (ground_count > 0) {
    o.ground_z = ground_sum / double(ground_count);
    o.ground_source = GroundSource::kGroundSurface;
  } else if (raw.attribute_ground && !o.solids.empty()) {
    o.ground_z = raw.attribute_ground;
    o.ground_source = GroundSource::kAttribute;
  } else if (std::isfinite(lowest)) {
    o.ground_z = lowest;
    o.ground_source = GroundSource::kLowestVertex;
  } else if (o.flat_role == FlatRole::kGround && !o.flat_surfaces.empty()) {
    o.ground_source = GroundSource::kFlatSurface;
  }
  return open_solid;
}

CityModel assemble(ReaderState& state, CityModel model, const Place& place) {
  if (state.options.lod && state.lods_present.count(*state.options.lod) == 0) {
    std::string present;
    for (const std::string& l : state.lods_present) present += (present.empty() ? "" : ", ") + l;
    place.fail("no object has LoD " + *state.options.lod +
               " (present: " + (present.empty() ? "none" : present) + ")");
  }
  // Parents' ground attributes reach parts that have none (3DBAG: on the Building).
  std::unordered_map<std::string, std::optional<double>> attribute_ground;
  for (const RawObject& r : state.objects) attribute_ground[r.object.id] = r.attribute_ground;
  for (RawObject& r : state.objects) {
    for (const std::string& p : r.parents) {
      const auto it = attribute_ground.find(p);
      if (it == attribute_ground.end()) {
        place.fail_object(r.object.id, "parent \"" + p + "\" is not in the file");
      }
      if (!r.attribute_ground && it->second) r.attribute_ground = it->second;
    }
  }
  // The bounds cut, before the costly per-object checks. A geometry-less parent is kept when
  // one of its children is.
  std::vector<char> keep(state.objects.size(), 1);
  std::set<std::string> kept_parents;
  if (state.options.bounds) {
    for (std::size_t n = 0; n < state.objects.size(); ++n) {
      const RawObject& r = state.objects[n];
      if (!r.has_geometry) continue;
      keep[n] = state.options.bounds->intersects(object_box(r.object)) ? 1 : 0;
      if (keep[n]) kept_parents.insert(r.parents.begin(), r.parents.end());
    }
    for (std::size_t n = 0; n < state.objects.size(); ++n) {
      const RawObject& r = state.objects[n];
      if (!r.has_geometry) keep[n] = kept_parents.count(r.object.id) != 0 ? 1 : 0;
    }
  }
  for (std::size_t n = 0; n < state.objects.size(); ++n) {
    RawObject& r = state.objects[n];
    if (!keep[n]) {
      ++model.objects_outside_bounds;
      continue;
    }
    const bool open_solid = finish_object(r, place);
    CityObject& o = r.object;
    if (open_solid) model.open_solid_objects.push_back(o.id);
    ++model.count_by_type[o.type];
    if (!o.solids.empty()) ++model.count_by_ground_source[std::string(to_string(o.ground_source))];
    if (r.has_geometry && o.solids.empty()) ++model.objects_without_volume;
    if (r.lod_fallback) ++model.lod_fallbacks;
    model.objects.push_back(std::move(o));
  }
  model.lods_present.assign(state.lods_present.begin(), state.lods_present.end());
  std::sort(model.lods_present.begin(), model.lods_present.end(),
            [](const std::string& a, const std::string& b) {
              return lod_value(a) != lod_value(b) ? lod_value(a) < lod_value(b) : a < b;
            });
  update_box(model);
  return model;
}

template <class F>
Result<CityModel> guarded(const std::string& source_name, F&& body) {
  try {
    return body();
  } catch (const Refusal& r) {
    return make_error(ErrorCode::kInvalidInput, r.message);
  } catch (const json::exception& e) {
    return make_error(ErrorCode::kInvalidInput, source_name + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kBudgetExceeded, source_name + ": out of memory while reading");
  }
}

void check_size(std::size_t bytes, const CityReadOptions& options, const Place& place) {
  if (bytes > options.max_file_bytes) {
    place.fail("file of " + std::to_string(bytes) + " bytes is larger than the limit of " +
               std::to_string(options.max_file_bytes) + " bytes (CityReadOptions::max_file_bytes)");
  }
}

void check_top_type(const json& root, const char* expected, const Place& place) {
  if (!root.is_object()) place.fail(std::string("must be a JSON object (a ") + expected + ")");
  const auto t = root.find("type");
  if (t == root.end() || !t->is_string() || t->get<std::string>() != expected) {
    place.fail(std::string("\"type\" must be \"") + expected + "\"");
  }
}

}  // namespace

std::optional<std::string> parse_crs_reference(std::string_view text) {
  auto digits_after = [&](std::string_view prefix) -> std::optional<std::string> {
    if (text.substr(0, prefix.size()) != prefix) return std::nullopt;
    std::string_view rest = text.substr(prefix.size());
    // "urn:ogc:def:crs:EPSG:8.6:7415", ".../EPSG/0/7415": the code is after the last separator.
    const std::size_t cut = rest.find_last_of(":/");
    if (cut != std::string_view::npos) rest = rest.substr(cut + 1);
    if (rest.empty() || rest.size() > 9 ||
        !std::all_of(rest.begin(), rest.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return std::nullopt;
    }
    return "EPSG:" + std::string(rest);
  };
  for (std::string_view prefix :
       {"https://www.opengis.net/def/crs/EPSG/", "http://www.opengis.net/def/crs/EPSG/",
        "urn:ogc:def:crs:EPSG:", "EPSG:"}) {
    if (auto crs = digits_after(prefix)) return crs;
  }
  return std::nullopt;
}

Result<CityModel> parse_cityjson(std::string_view text, const std::string& source_name,
                                 const CityReadOptions& options) {
  return guarded(source_name, [&]() -> Result<CityModel> {
    const Place place{source_name + ": "};
    check_size(text.size(), options, place);
    check_nesting(text, options.max_nesting_depth, place);
    const json root = parse_json(text, place);
    check_top_type(root, "CityJSON", place);
    CityModel model;
    model.source_file = source_name;
    model.format = "cityjson";
    model.version = read_version(root, place);
    model.crs = read_crs(root, model.crs_as_written, place);
    const Transform t = read_transform(root, model.version, place);
    const std::vector<Vec3> vertices = read_vertices(root, t, place);
    ReaderState state{options, {}, {}, {}};
    read_objects(root, vertices, place, state);
    return assemble(state, std::move(model), place);
  });
}

Result<CityModel> parse_cityjson_seq(std::string_view text, const std::string& source_name,
                                     const CityReadOptions& options) {
  return guarded(source_name, [&]() -> Result<CityModel> {
    check_size(text.size(), options, Place{source_name + ": "});
    CityModel model;
    model.source_file = source_name;
    model.format = "cityjsonseq";
    ReaderState state{options, {}, {}, {}};
    Transform t;
    std::size_t line_no = 0;
    std::size_t start = 0;
    bool header_seen = false;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      const std::string_view line = text.substr(start, end - start);
      start = end + 1;
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      const Place place{source_name + ":" + std::to_string(line_no) + ": "};
      check_nesting(line, options.max_nesting_depth, place);
      const json root = parse_json(line, place);
      if (!header_seen) {
        check_top_type(root, "CityJSON", place);
        model.version = read_version(root, place);
        model.crs = read_crs(root, model.crs_as_written, place);
        t = read_transform(root, model.version, place);
        // The header's own objects, if any (the specification wants none).
        const std::vector<Vec3> vertices = read_vertices(root, t, place);
        read_objects(root, vertices, place, state);
        header_seen = true;
        continue;
      }
      check_top_type(root, "CityJSONFeature", place);
      const std::vector<Vec3> vertices = read_vertices(root, t, place);
      read_objects(root, vertices, place, state);
    }
    const Place place{source_name + ": "};
    if (!header_seen) place.fail("empty CityJSONSeq: no \"CityJSON\" header line");
    return assemble(state, std::move(model), place);
  });
}

Result<CityModel> read_cityjson(const std::string& path, const CityReadOptions& options) {
  // A FIFO or a device is refused unread, a file above the cap unread (core/files.h).
  const Result<std::string> read =
      read_regular_file(path, std::size_t(options.max_file_bytes), "a CityJSON file");
  if (!read) return read.error();
  const std::string& text = *read;
  const bool seq = path.size() >= 6 && path.compare(path.size() - 6, 6, ".jsonl") == 0;
  return seq ? parse_cityjson_seq(text, path, options) : parse_cityjson(text, path, options);
}

}  // namespace corridor::city
