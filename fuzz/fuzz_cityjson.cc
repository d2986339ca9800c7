// libFuzzer target: the CityJSON and CityJSONSeq readers, and the voxelizer on what they read.
//
// The first byte picks the reader (even: CityJSON, odd: CityJSONSeq), the rest is the text. Any
// input must give a CityModel or an Error naming the source, never a crash, an escaped
// exception, a hang or a sanitizer report. A model that reads is moved to its box's corner and
// voxelized into a small lattice there, which must succeed (some object overlaps it) unless the
// model has no geometry at all.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "corridor/city/cityjson.h"
#include "corridor/city/voxelize.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool seq = (data[0] & 1) != 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  corridor::city::CityReadOptions options;
  options.max_file_bytes = 1 << 20;
  corridor::Result<corridor::city::CityModel> model =
      seq ? corridor::city::parse_cityjson_seq(text, "<fuzz>", options)
          : corridor::city::parse_cityjson(text, "<fuzz>", options);
  if (!model) {
    if (model.error().message.find("<fuzz>") == std::string_view::npos) __builtin_trap();
    return 0;
  }
  if (model->box.empty) return 0;
  corridor::city::translate(*model, -model->box.min);
  corridor::LatticeGeometry g;
  g.origin = corridor::Vec3(-0.5, -0.5, -0.5);
  g.resolution = corridor::Vec3(1.0, 1.0, 1.0);
  g.size = {16, 16, 8};
  corridor::OccupancyMap map(g);
  const auto report = corridor::city::voxelize(*model, map);
  if (!report) __builtin_trap();  // the box's corner is in the lattice: something overlaps
  if (report->building_nodes + report->other_nodes + report->ground_nodes + report->free_nodes !=
      g.node_count()) {
    __builtin_trap();
  }
  return 0;
}
