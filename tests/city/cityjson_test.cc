// The CityJSON readers on the shipped files (counts, CRS, LoDs, ground) and on hostile input.
#include "corridor/city/cityjson.h"

#include <gtest/gtest.h>

#include <string>

#include "city_test_support.h"

namespace corridor::city {
namespace {

using test::city_file;

CityModel read_ok(const std::string& name, const CityReadOptions& options = {}) {
  Result<CityModel> m = read_cityjson(city_file(name), options);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
  return m.ok() ? std::move(*m) : CityModel{};
}

TEST(CityJson, Delfshaven) {
  const CityModel m = read_ok("delfshaven.city.json");
  EXPECT_EQ(m.version, "2.0");
  EXPECT_EQ(m.crs, "EPSG:7415");
  EXPECT_EQ(m.crs_as_written, "https://www.opengis.net/def/crs/EPSG/0/7415");
  EXPECT_EQ(m.objects.size(), 853u);
  EXPECT_EQ(m.count_by_type.at("Building"), 853);
  EXPECT_EQ(m.building_count(), 853u);
  EXPECT_EQ(m.lods_present, std::vector<std::string>{"2"});
  EXPECT_EQ(m.count_by_ground_source.at("ground_surface"), 853);
  // Seven shells have a roof face or wall strip missing (see cityjson.h), none is refused.
  EXPECT_EQ(m.open_solid_objects.size(), 7u);
  // The README's extent: 1045 m x 650 m, z 0 to 41.2 m, from the transform's translate.
  EXPECT_NEAR(m.box.min.x(), 90409.32, 1.0);
  EXPECT_NEAR(m.box.max.x() - m.box.min.x(), 1045.0, 1.0);
  EXPECT_NEAR(m.box.max.y() - m.box.min.y(), 650.0, 1.0);
  EXPECT_NEAR(m.box.min.z(), 0.0, 1e-9);
  EXPECT_NEAR(m.box.max.z(), 41.2, 0.05);
}

TEST(CityJson, DelftCountsEveryType) {
  const CityModel m = read_ok("delft.json");
  EXPECT_EQ(m.crs, "EPSG:7415");
  const std::map<std::string, int> expected = {
      {"Bridge", 3},       {"Building", 160}, {"GenericCityObject", 54}, {"LandUse", 81},
      {"PlantCover", 126}, {"Road", 143},     {"WaterBody", 3}};
  EXPECT_EQ(m.count_by_type, expected);
  EXPECT_EQ(m.building_count(), 160u);
  // LoD1 IMGeo solids: roofs and walls, no floor; their ground is their lowest vertex.
  EXPECT_EQ(m.open_solid_objects.size(), 160u);
  EXPECT_EQ(m.count_by_ground_source.at("lowest_vertex"), 160);
  int ground = 0;
  int sheets = 0;
  for (const CityObject& o : m.objects) {
    if (o.label == Label::kBuilding) {
      EXPECT_EQ(o.lod, "1");
      EXPECT_EQ(o.solids.size(), 1u);
    } else {
      EXPECT_EQ(o.label, Label::kOther);
      ground += o.flat_role == FlatRole::kGround ? 1 : 0;
      sheets += o.flat_role == FlatRole::kSheet ? 1 : 0;
    }
  }
  EXPECT_EQ(ground, 81 + 143 + 3);  // land use, roads, water
  EXPECT_EQ(sheets, 3 + 54 + 126);  // bridges, generic objects, plant cover
}

TEST(CityJson, RotterdamSubsetHasNoCrs) {
  const CityModel m = read_ok("rotterdam_subset.json");
  EXPECT_FALSE(m.crs.has_value());
  EXPECT_TRUE(m.crs_as_written.empty());
  EXPECT_EQ(m.count_by_type.at("Building"), 16);
  // LoD2 MultiSurfaces, closed as seen from above: volumes.
  EXPECT_EQ(m.building_count(), 16u);
  EXPECT_TRUE(m.open_solid_objects.empty());
}

TEST(CityJson, MultiLodChoosesTheLod) {
  const CityModel high = read_ok("multi_lod.json");
  EXPECT_EQ(high.lods_present, (std::vector<std::string>{"1.2", "1.3", "2.2"}));
  EXPECT_FALSE(high.crs.has_value());
  ASSERT_EQ(high.objects.size(), 10u);
  for (const CityObject& o : high.objects) EXPECT_EQ(o.lod, "2.2");
  EXPECT_EQ(high.count_by_ground_source.at("ground_surface"), 10);
  CityReadOptions options;
  options.lod = "1.2";
  const CityModel low = read_ok("multi_lod.json", options);
  for (const CityObject& o : low.objects) EXPECT_EQ(o.lod, "1.2");
  // LoD 1.2 has no GroundSurface semantics: the 3DBAG attribute h_maaiveld gives the ground.
  EXPECT_EQ(low.count_by_ground_source.at("attribute"), 10);
  const auto b = std::find_if(low.objects.begin(), low.objects.end(),
                              [](const CityObject& o) { return o.id == "6751773"; });
  ASSERT_NE(b, low.objects.end());
  EXPECT_DOUBLE_EQ(*b->ground_z, 5.254);
  options.lod = "3.1";
  const Result<CityModel> none = read_cityjson(city_file("multi_lod.json"), options);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no object has LoD 3.1 (present: 1.2, 1.3, 2.2)"),
            std::string::npos)
      << none.error().message;
}

TEST(CityJson, SequenceWithBuildingParts) {
  const CityModel m = read_ok("small.city.jsonl");
  EXPECT_EQ(m.format, "cityjsonseq");
  EXPECT_EQ(m.crs, "EPSG:7415");
  EXPECT_EQ(m.count_by_type.at("Building"), 3);
  EXPECT_EQ(m.count_by_type.at("BuildingPart"), 3);
  EXPECT_EQ(m.lods_present, (std::vector<std::string>{"0", "1.2", "1.3", "2.2"}));
  // The volumes are the parts'; the Buildings hold LoD0 footprints only.
  EXPECT_EQ(m.building_count(), 3u);
  for (const CityObject& o : m.objects) {
    if (o.type == "BuildingPart") {
      EXPECT_EQ(o.parent_id + "-0", o.id);
      EXPECT_EQ(o.lod, "2.2");
      EXPECT_FALSE(o.solids.empty());
    } else {
      EXPECT_EQ(o.lod, "0");
      EXPECT_TRUE(o.solids.empty());
      EXPECT_EQ(o.flat_role, FlatRole::kOutline);
      // 3DBAG: roof height above ground from b3_h_dak_max - b3_h_maaiveld.
      ASSERT_TRUE(o.measured_height_m.has_value());
      EXPECT_GT(*o.measured_height_m, 2.0);
    }
  }
  EXPECT_EQ(m.objects_without_volume, 3);
}

TEST(CityJson, BoundsCutKeepsOnlyObjectsMeetingIt) {
  CityReadOptions options;
  // A 100 m square in the middle of Delfshaven (RD New metres).
  options.bounds = PlanarBounds{Vec2(90909.0, 435740.0), Vec2(91009.0, 435840.0)};
  const CityModel m = read_ok("delfshaven.city.json", options);
  EXPECT_GT(m.objects.size(), 0u);
  EXPECT_LT(m.objects.size(), 853u);
  EXPECT_EQ(int(m.objects.size()) + m.objects_outside_bounds, 853);
  for (const CityObject& o : m.objects) EXPECT_TRUE(options.bounds->intersects(object_box(o)));
}

TEST(CityJson, CrsReferenceForms) {
  EXPECT_EQ(parse_crs_reference("https://www.opengis.net/def/crs/EPSG/0/7415"), "EPSG:7415");
  EXPECT_EQ(parse_crs_reference("http://www.opengis.net/def/crs/EPSG/0/28992"), "EPSG:28992");
  EXPECT_EQ(parse_crs_reference("urn:ogc:def:crs:EPSG::7415"), "EPSG:7415");
  EXPECT_EQ(parse_crs_reference("urn:ogc:def:crs:EPSG:8.6:32632"), "EPSG:32632");
  EXPECT_EQ(parse_crs_reference("EPSG:4326"), "EPSG:4326");
  EXPECT_FALSE(parse_crs_reference("RD New").has_value());
  EXPECT_FALSE(parse_crs_reference("urn:ogc:def:crs:EPSG::").has_value());
  EXPECT_FALSE(parse_crs_reference("EPSG:74x5").has_value());
}

// ---- Hostile input: one message each, naming the file, the object, and what is wrong. ----

// A unit cube building "b" as CityJSON 2.0; pieces replaceable by the tests.
struct Doc {
  std::string version = "\"2.0\"";
  std::string transform = R"({"scale": [0.001, 0.001, 0.001], "translate": [1000, 2000, 0]})";
  std::string vertices =
      "[[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,1000],[1000,0,1000],[1000,1000,1000],"
      "[0,1000,1000]]";
  std::string boundaries =
      "[[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]";
  std::string geometry_type = "Solid";
  std::string metadata = R"({"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"})";
  std::string text() const {
    return "{\"type\": \"CityJSON\", \"version\": " + version + ", \"transform\": " + transform +
           ", \"metadata\": " + metadata + ", \"CityObjects\": {\"b\": {\"type\": \"Building\", " +
           "\"geometry\": [{\"type\": \"" + geometry_type +
           "\", \"lod\": \"2\", \"boundaries\": " + boundaries + "}]}}, \"vertices\": " + vertices +
           "}";
  }
};

std::string refusal(const std::string& text, const CityReadOptions& options = {}) {
  const Result<CityModel> m = parse_cityjson(text, "city.json", options);
  EXPECT_FALSE(m.ok());
  if (m.ok()) return {};
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(m.error().message.rfind("city.json: ", 0), 0u) << m.error().message;
  return m.error().message;
}

void expect_has(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(CityJsonHostile, TheCubeItselfReads) {
  const Result<CityModel> m = parse_cityjson(Doc{}.text(), "city.json");
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->objects.size(), 1u);
  EXPECT_EQ(m->objects[0].solids.size(), 1u);
  EXPECT_TRUE(m->open_solid_objects.empty());
  EXPECT_DOUBLE_EQ(m->box.min.x(), 1000.0);
  EXPECT_DOUBLE_EQ(m->box.max.y(), 2001.0);
}

TEST(CityJsonHostile, VertexIndexOutOfRange) {
  Doc d;
  d.boundaries = "[[[[0,3,2,1]],[[4,5,6,8]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]";
  const std::string m = refusal(d.text());
  expect_has(m, "object b: geometry 0 shell 0 surface 1: vertex index 8 out of range");
}

TEST(CityJsonHostile, ZeroScale) {
  Doc d;
  d.transform = R"({"scale": [0.001, 0, 0.001], "translate": [0, 0, 0]})";
  expect_has(refusal(d.text()), "transform.scale[1] is 0");
}

TEST(CityJsonHostile, EmptySolid) {
  Doc d;
  d.boundaries = "[]";
  expect_has(refusal(d.text()), "object b: geometry 0: empty solid");
  d.boundaries = "[[]]";
  expect_has(refusal(d.text()), "object b: geometry 0 shell 0: empty shell");
}

TEST(CityJsonHostile, UnclosedSolid) {
  Doc d;  // the cube without its roof
  d.boundaries = "[[[[0,3,2,1]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]";
  expect_has(refusal(d.text()), "object b: LoD 2 solid 0 is not closed: 100 %");
}

TEST(CityJsonHostile, HugeAndNonFiniteCoordinates) {
  Doc d;
  d.version = "\"1.0\"";
  d.transform = "null";
  d.vertices = "[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1e308]]";
  const std::string text = [&] {
    std::string t = d.text();
    t.replace(t.find("\"transform\": null, "), 19, "");
    return t;
  }();
  expect_has(refusal(text), "vertex 7 has a non-finite or huge coordinate 1e+308");
  Doc n;
  n.vertices =
      "[[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,1000],[1000,0,1000],"
      "[1000,1000,1000],[0,1000,NaN]]";
  expect_has(refusal(n.text()), "not valid JSON");
  Doc f;
  f.vertices = "[[0,0,0.5]]";
  expect_has(refusal(f.text()), "vertex 0: coordinates must be integers");
}

TEST(CityJsonHostile, WrongTypesAndMissingKeys) {
  Doc d;
  d.vertices = "\"many\"";
  expect_has(refusal(d.text()), "\"vertices\" must be an array, not string");
  Doc b;
  b.boundaries = "[[[[0,3,2,\"1\"]]]]";
  expect_has(refusal(b.text()),
             "object b: geometry 0 shell 0 surface 0: vertex index must be an "
             "integer, not string");
  expect_has(refusal(R"({"type": "CityJSON", "version": "2.0", "transform": )" + Doc{}.transform +
                     R"(, "vertices": []})"),
             "missing key \"CityObjects\"");
  expect_has(refusal(R"({"type": "CityJSONFeature"})"), "\"type\" must be \"CityJSON\"");
  Doc v;
  v.version = "\"3.0\"";
  expect_has(refusal(v.text()), "CityJSON version \"3.0\" is not one corridor reads");
  Doc c;
  c.metadata = R"({"referenceSystem": "Amersfoort"})";
  expect_has(refusal(c.text()), "metadata.referenceSystem \"Amersfoort\" is not a CRS reference");
  Doc t;
  t.transform = R"({"scale": [1, 1, 1]})";
  expect_has(refusal(t.text()), "transform: missing key \"translate\"");
}

TEST(CityJsonHostile, SizeAndNestingCaps) {
  CityReadOptions small;
  small.max_file_bytes = 100;
  expect_has(refusal(Doc{}.text(), small), "bytes is larger than the limit of 100 bytes");
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  expect_has(refusal(deep), "nesting deeper than 64 levels at byte 64");
  // The file reader refuses by size before reading the file.
  CityReadOptions tiny;
  tiny.max_file_bytes = 1000;
  const Result<CityModel> m = read_cityjson(city_file("delft.json"), tiny);
  ASSERT_FALSE(m.ok());
  expect_has(m.error().message,
             "delft.json: the file is 1.4 MiB, more than the 1000 bytes a CityJSON file may have");
  const Result<CityModel> missing = read_cityjson(city_file("no_such_file.json"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
}

TEST(CityJsonHostile, SequenceNamesTheLine) {
  const std::string header =
      R"({"type":"CityJSON","version":"2.0","transform":{"scale":[1,1,1],"translate":[0,0,0]},"CityObjects":{},"vertices":[]})";
  const std::string feature =
      R"({"type":"CityJSONFeature","id":"f","CityObjects":{"f":{"type":"Building","geometry":[{"type":"Solid","lod":"1","boundaries":[[[[0,1,9]]]]}]}},"vertices":[[0,0,0],[1,0,0],[1,1,0]]})";
  const Result<CityModel> m = parse_cityjson_seq(header + "\n\n" + feature + "\n", "s.jsonl");
  ASSERT_FALSE(m.ok());
  expect_has(m.error().message,
             "s.jsonl:3: object f: geometry 0 shell 0 surface 0: vertex index 9");
  const Result<CityModel> bad =
      parse_cityjson_seq(header + "\n{\"type\": \"CityJSON\"}\n", "s.jsonl");
  ASSERT_FALSE(bad.ok());
  expect_has(bad.error().message, "s.jsonl:2: \"type\" must be \"CityJSONFeature\"");
  const Result<CityModel> empty = parse_cityjson_seq("\n\n", "s.jsonl");
  ASSERT_FALSE(empty.ok());
  expect_has(empty.error().message, "no \"CityJSON\" header line");
}

}  // namespace
}  // namespace corridor::city
