// libFuzzer target: the OpenStreetMap reader (city/osm_reader.h) on arbitrary bytes, as XML and
// as PBF. Any input must give a model or one error, never a crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "corridor/city/osm_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The first byte picks the format so that one corpus exercises both parsers.
  const bool pbf = size > 0 && (data[0] & 1) != 0;
  const corridor::city::OsmReadOptions options;
  const auto model = corridor::city::parse_osm(pbf ? text.substr(1) : text, "<fuzz>",
                                               pbf ? "pbf" : "osm", options);
  (void)model;
  return 0;
}
