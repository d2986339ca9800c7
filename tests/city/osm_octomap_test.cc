// The OpenStreetMap and OctoMap readers on the shipped files, checked against independent
// computations written here: the OSM footprints parsed from the XML text with a regex-free scan
// and a point-in-polygon test (no libosmium), the octree queried point by point (no overlap
// arithmetic).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "corridor/city/octomap_reader.h"
#include "corridor/city/osm_reader.h"
#include "corridor/city/voxelize.h"

namespace corridor::city {
namespace {

std::string city_file(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/data/cities/" + name;
}

// The value of attribute `key` in one XML tag's text, or "".
std::string attribute(const std::string& tag, const std::string& key) {
  const std::string needle = " " + key + "=\"";
  const std::size_t at = tag.find(needle);
  if (at == std::string::npos) return "";
  const std::size_t from = at + needle.size();
  return tag.substr(from, tag.find('"', from) - from);
}

struct Footprint {
  std::vector<Vec2> lon_lat;
  bool levels = false;
};

// Building ways of an OSM XML file, by way id, read line by line.
std::map<std::string, Footprint> footprints(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, Vec2> nodes;
  std::map<std::string, Footprint> buildings;
  std::string line, way;
  Footprint current;
  bool building = false;
  while (std::getline(in, line)) {
    if (line.find("<node ") != std::string::npos) {
      nodes[attribute(line, "id")] = {std::stod(attribute(line, "lon")),
                                      std::stod(attribute(line, "lat"))};
    } else if (line.find("<way ") != std::string::npos) {
      way = attribute(line, "id");
      current = {};
      building = false;
    } else if (!way.empty() && line.find("<nd ") != std::string::npos) {
      current.lon_lat.push_back(nodes.at(attribute(line, "ref")));
    } else if (!way.empty() && line.find("k=\"building\"") != std::string::npos) {
      building = true;
    } else if (!way.empty() && line.find("k=\"building:levels\"") != std::string::npos) {
      current.levels = true;
    } else if (line.find("</way>") != std::string::npos) {
      if (building && current.lon_lat.size() >= 4) buildings[way] = current;
      way.clear();
    }
  }
  return buildings;
}

bool inside(const std::vector<Vec2>& ring, const Vec2& p) {
  bool in = false;
  for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++) {
    if ((ring[a].y() > p.y()) != (ring[b].y() > p.y()) &&
        p.x() < ring[a].x() + (p.y() - ring[a].y()) * (ring[b].x() - ring[a].x()) /
                                  (ring[b].y() - ring[a].y())) {
      in = !in;
    }
  }
  return in;
}

TEST(OsmReader, MunichBuildingsAndTheirHeights) {
  OsmReadStats stats;
  Result<CityModel> model = read_osm(city_file("munich_small.osm"), {}, &stats);
  ASSERT_TRUE(model) << model.error().message;
  // 34 building ways in the file: one has a single node (not a ring), one is a
  // self-intersecting outline the assembler refuses (way 275490781, extruded as drawn); the
  // building relation's member ways are not in the extract.
  EXPECT_EQ(model->objects.size(), 32u);
  EXPECT_EQ(stats.buildings_not_closed, 1);
  EXPECT_EQ(stats.outlines_as_drawn, 1);
  EXPECT_EQ(stats.incomplete_relations, 1);
  EXPECT_EQ(model->count_by_height_source.at("levels"), 9);
  EXPECT_EQ(model->count_by_height_source.at("default"), 23);
  EXPECT_EQ(*model->crs, "EPSG:4326");
  for (const CityObject& o : model->objects) {
    const CityBox box = object_box(o);
    // building:levels = 2 everywhere here: 2 x 3 m; else the default 10 m.
    EXPECT_DOUBLE_EQ(box.max.z(), o.height_source == "levels" ? 6.0 : 10.0) << o.id;
    EXPECT_DOUBLE_EQ(box.min.z(), 0.0) << o.id;
  }
}

// Voxel labels at 3 m (below every roof) against the footprints, in lon/lat: a local lattice
// whose x, y are longitude and latitude (no frame needed to compare).
TEST(OsmReader, VoxelsMatchFootprintsPointInPolygon) {
  Result<CityModel> model = read_osm(city_file("munich_small.osm"), {});
  ASSERT_TRUE(model);
  LatticeGeometry g;
  g.origin = Vec3(10.068, 48.135, 0.0);
  g.resolution = Vec3(0.00002, 0.00002, 3.0);  // about 1.5 m x 2.2 m
  g.size = {151, 101, 5};
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.default_ground_z = 0.0;
  options.rule = VoxelRule::kCentre;  // compared with centre-in-solid tests
  ASSERT_TRUE(voxelize(*model, map, options));
  const std::map<std::string, Footprint> buildings = footprints(city_file("munich_small.osm"));
  ASSERT_EQ(buildings.size(), 32u);  // every building way with at least 4 node references
  int inside_count = 0, checked = 0;
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const Vec2 p = g.position(NodeIndex{i, j, 1}).head<2>();
      bool in = false;
      for (const auto& [id, f] : buildings) in = in || inside(f.lon_lat, p);
      EXPECT_EQ(map.label(NodeIndex{i, j, 1}) == Label::kBuilding, in) << i << ", " << j;
      inside_count += in ? 1 : 0;
      ++checked;
    }
  }
  EXPECT_GT(inside_count, 500);  // the test is not vacuous
  EXPECT_LT(inside_count, checked / 2);
  // Five hand-picked points: inside way 275490754 (2 levels: building at 3 m, free at 9 m),
  // inside way 513995870 (default 10 m: building at 9 m), and in the streets.
  auto label_at = [&](double lon, double lat, double z) {
    return map.label(*g.nearest({lon, lat, z}));
  };
  EXPECT_EQ(label_at(10.07033, 48.13575, 3.0), Label::kBuilding);
  EXPECT_EQ(label_at(10.07033, 48.13575, 9.0), Label::kFree);
  EXPECT_EQ(label_at(10.06947, 48.13568, 9.0), Label::kBuilding);
  EXPECT_EQ(label_at(10.0683, 48.1352, 3.0), Label::kFree);
  EXPECT_EQ(label_at(10.0705, 48.1368, 3.0), Label::kFree);
}

TEST(OsmReader, HeightTags) {
  EXPECT_EQ(parse_osm_metres("12"), 12.0);
  EXPECT_EQ(parse_osm_metres("12.5 m"), 12.5);
  EXPECT_EQ(parse_osm_metres("7m"), 7.0);
  EXPECT_FALSE(parse_osm_metres("40 ft"));
  EXPECT_FALSE(parse_osm_metres("3;4"));
  EXPECT_FALSE(parse_osm_metres(""));
  EXPECT_FALSE(parse_osm_metres("nan"));
}

TEST(OsmReader, HostileFiles) {
  const std::string dir = std::string(CORRIDOR_BINARY_DIR) + "/osm_reader_test_data";
  std::filesystem::create_directories(dir);
  const std::string broken = dir + "/broken.osm";
  std::ofstream(broken) << "<?xml version='1.0'?>\n<osm version=\"0.6\">\n<node id=\"1\" lat=";
  Result<CityModel> m = read_osm(broken, {});
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("broken.osm: not readable as OpenStreetMap data"),
            std::string::npos)
      << m.error().message;
  const std::string empty = dir + "/streets.osm";
  std::ofstream(empty) << "<?xml version='1.0'?>\n<osm version=\"0.6\">\n<node id=\"1\" "
                          "lat=\"48\" lon=\"10\"/>\n</osm>\n";
  m = read_osm(empty, {});
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("no buildings"), std::string::npos) << m.error().message;
  EXPECT_FALSE(read_osm(dir + "/missing.osm", {}));
}

TEST(OctomapReader, Geb079ResampledAgainstPointQueries) {
  Result<OctomapTree> tree = OctomapTree::read(city_file("geb079.bt"));
  ASSERT_TRUE(tree) << tree.error().message;
  EXPECT_EQ(tree->node_count(), 532566u);  // the header's "size"
  EXPECT_DOUBLE_EQ(tree->resolution(), 0.08);
  const CityBox box = tree->box();
  LatticeGeometry g;
  g.origin = Vec3::Zero();
  g.resolution = Vec3(0.4, 0.4, 0.4);
  g.size = {int((box.max.x() - box.min.x()) / 0.4) + 1, int((box.max.y() - box.min.y()) / 0.4) + 1,
            int((box.max.z() - box.min.z()) / 0.4) + 1};
  std::map<std::string, long long> counts;
  const OccupancyMap occupied_unknown = tree->resample(g, box.min, {}, &counts);
  const OccupancyMap free_unknown = tree->resample(g, box.min, {std::nullopt, false});
  EXPECT_EQ(counts["occupied"] + counts["free"] + counts["unknown"], (long long)g.node_count());
  EXPECT_GT(counts["occupied"], 1000);
  EXPECT_GT(counts["free"], 1000);
  // Independent: the leaf at each node's centre (octomap's own point query). An occupied centre
  // leaf makes the node occupied; a known-free node has no occupied centre leaf; an unknown
  // centre with no leaf cannot be known-occupied from that leaf, and a node unknown to the
  // resampling has no leaf at its centre.
  octomap::OcTree raw(city_file("geb079.bt"));
  int occupied_centres = 0;
  for (NodeId id = 0; id < NodeId(g.node_count()); ++id) {
    const Vec3 p = g.position(id) + box.min;
    const octomap::OcTreeNode* leaf = raw.search(p.x(), p.y(), p.z());
    if (leaf != nullptr && raw.isNodeOccupied(leaf)) {
      ++occupied_centres;
      EXPECT_EQ(occupied_unknown.label(id), Label::kBuilding) << p.transpose();
    }
    if (occupied_unknown.label(id) == Label::kFree) {
      EXPECT_TRUE(leaf == nullptr || !raw.isNodeOccupied(leaf)) << p.transpose();
    }
    if (free_unknown.label(id) == Label::kOther) ADD_FAILURE() << "unknown: free gave other";
    if (occupied_unknown.label(id) == Label::kOther) {
      EXPECT_EQ(leaf, nullptr) << p.transpose();  // unknown: nothing known at its centre
    }
  }
  EXPECT_GT(occupied_centres, 500);
  // A threshold above every leaf's occupancy leaves nothing occupied.
  const OccupancyMap none = tree->resample(g, box.min, {0.9999, false});
  for (Label l : none.labels()) EXPECT_NE(l, Label::kBuilding);
}

TEST(OctomapReader, RefusesWhatIsNotAnOctree) {
  const std::string dir = std::string(CORRIDOR_BINARY_DIR) + "/osm_reader_test_data";
  std::filesystem::create_directories(dir);
  const std::string text = dir + "/not.bt";
  std::ofstream(text) << "hello\n";
  Result<OctomapTree> t = OctomapTree::read(text);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("not.bt:1: not an OctoMap .bt file"), std::string::npos)
      << t.error().message;
  const std::string header_only = dir + "/header.bt";
  std::ofstream(header_only) << "# Octomap OcTree binary file\nid OcTree\nsize 10\nres 0.1\n";
  t = OctomapTree::read(header_only);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("ends before its 'data' line"), std::string::npos)
      << t.error().message;
}

}  // namespace
}  // namespace corridor::city
