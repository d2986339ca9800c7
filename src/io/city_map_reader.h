// The city part of the scenario reader (docs/formats.md, "City maps and georeferenced scenarios"):
// `map:` with a `source`, `limits:`, and start/goal written as {lat, lon, agl|amsl} or
// {x, y, agl|amsl}. scenario_reader.cc calls it from one place per section; everything that
// needs the city file (CRS, lattice, terrain, endpoints in the local frame) is resolved in
// `finish`, after every other key has been read.
//
// Same rules as the rest of the reader (yaml_fields.h): the first error wins and names the file,
// the key and its line; nothing is guessed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "corridor/io/scenario.h"
#include "yaml_fields.h"

namespace corridor::city_keys {

// Whether the scenario's `map:` section names a city file (has a `source` key).
bool names_city_file(const yaml::Fields& top);

class CityScenarioReader {
 public:
  CityScenarioReader(yaml::Reader& reader, std::string scenario_source, std::size_t max_nodes,
                     const StopCondition* stop = nullptr)
      : reader_(reader),
        scenario_source_(std::move(scenario_source)),
        max_nodes_(max_nodes),
        stop_(stop) {}

  // The `map:` section of a city scenario.
  void read_map(const yaml::Fields& top);
  // The `limits:` section (optional; box worlds too, in local coordinates).
  void read_limits(const yaml::Fields& top);
  // `start` / `goal` written as a map; false when the value is not a map (read as [x, y, z]).
  bool read_endpoint(const yaml::Fields& top, const char* key);
  // Reads the city file (when there is one), builds the lattice, the local frame and the
  // imported map, and puts endpoints and limits into the local frame.
  void finish(Scenario& s);

  // These keep the YAML node for messages about values found only after reading (an endpoint
  // outside the map). yaml-cpp 0.7's Node assignment is not noexcept, so the implicit move
  // assignment of a struct holding one may throw; nothing here relies on it not throwing.
  struct Endpoint {  // NOLINT(bugprone-exception-escape)
    YAML::Node node;
    std::string path;
    std::optional<Vec2> lat_lon;
    std::optional<Vec2> xy;
    double height = 0.0;
    bool agl = true;
  };
  struct Height {  // NOLINT(bugprone-exception-escape): as Endpoint
    YAML::Node node;
    std::string path;
    double value = 0.0;
    bool agl = true;
  };
  struct Zone {  // NOLINT(bugprone-exception-escape): as Endpoint
    YAML::Node node;
    std::string path;
    std::vector<Vec2> points;  // lat, lon or source-CRS x, y
    bool lat_lon = false;
    Height bottom, top;
  };

 private:
  std::optional<Height> read_height(const yaml::Fields& parent, const char* key);
  void resolve_box_world(Scenario& s);
  void resolve_city(Scenario& s);
  bool resolve_endpoints_and_limits(Scenario& s, const OccupancyMap* terrain);

  yaml::Reader& reader_;
  std::string scenario_source_;
  std::size_t max_nodes_;
  const StopCondition* stop_;  // voxelization and resampling poll it

  bool city_ = false;
  YAML::Node map_node_;
  struct Spec {
    std::string source, format, crs, lod, unknown = "occupied", height_datum;
    std::string voxelization = "cell";  // "cell" (conservative) or "centre" (voxelize.h)
    YAML::Node source_node, format_node, crs_node, bounds_node, height_node;
    std::optional<Vec2> bounds_min, bounds_max;  // source CRS x, y
    std::optional<Vec2> bounds_min_lat_lon, bounds_max_lat_lon;
    Vec3 resolution = Vec3::Ones();
    std::optional<double> height;
    double default_building_height = 10.0;
    double level_height = 3.0;
    std::optional<double> occupancy_threshold;
    std::optional<double> ground_amsl;
  } spec_;

  std::optional<Endpoint> start_, goal_;
  std::optional<Height> ceiling_, floor_;
  std::vector<Zone> zones_;
  YAML::Node limits_node_;
};

}  // namespace corridor::city_keys
