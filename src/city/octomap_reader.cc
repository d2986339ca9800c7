#include "corridor/city/octomap_reader.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "corridor/core/files.h"

namespace corridor::city {
namespace {

// liboctomap reports problems on std::cerr; the reader reports them through Result instead.
class CerrCapture {
 public:
  CerrCapture() : old_(std::cerr.rdbuf(captured_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(old_); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string text() const {
    std::string t = captured_.str();
    while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
    if (t.size() > 200) t.resize(200);
    return t;
  }

 private:
  std::ostringstream captured_;
  std::streambuf* old_;
};

struct Header {
  std::string id;
  long long size = -1;
  double resolution = 0.0;
};

// The text header of a .bt or .ot file, up to and including the line "data".
Result<Header> read_header(std::istream& in, const std::string& path, bool binary) {
  const std::string magic = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  std::string line;
  if (!std::getline(in, line) || line.compare(0, magic.size(), magic) != 0) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ":1: not an OctoMap " + (binary ? ".bt" : ".ot") +
                          " file (expected the first line '" + magic + "')");
  }
  Header h;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "data") break;
    if (key == "id") {
      words >> h.id;
    } else if (key == "size") {
      words >> h.size;
    } else if (key == "res") {
      words >> h.resolution;
    } else {
      std::string message = path + ":" + std::to_string(line_no);
      message += ": unknown OctoMap header key '";
      message += key;
      message += "' (expected id, size, res or data)";
      return make_error(ErrorCode::kInvalidInput, std::move(message));
    }
    if (words.fail()) {
      std::string message = path + ":" + std::to_string(line_no);
      message += ": unreadable value of '";
      message += key;
      message += "'";
      return make_error(ErrorCode::kInvalidInput, std::move(message));
    }
  }
  if (in.eof() && line != "data") {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": the OctoMap header ends before its 'data' line (truncated file?)");
  }
  if (binary && h.id.empty()) h.id = "OcTree";  // old .bt files have no id line
  if (h.id != "OcTree") {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": OctoMap tree type '" + h.id +
                          "' is not supported (expected OcTree: occupancy leaves)");
  }
  if (!(h.resolution > 0.0) || !std::isfinite(h.resolution) || h.size < 0) {
    return make_error(ErrorCode::kInvalidInput,
                      path +
                          ": the OctoMap header needs a resolution 'res' > 0 and a node count "
                          "'size' >= 0");
  }
  return h;
}

}  // namespace

struct OctomapTree::Impl {
  std::unique_ptr<octomap::OcTree> tree;
};

OctomapTree::OctomapTree(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OctomapTree::OctomapTree(OctomapTree&&) noexcept = default;
OctomapTree& OctomapTree::operator=(OctomapTree&&) noexcept = default;
OctomapTree::~OctomapTree() = default;

Result<OctomapTree> OctomapTree::read(const std::string& path) {
  // liboctomap streams the file: it is checked, not read, here (core/files.h).
  if (Status ok = check_regular_file(path, kMaxOctomapFileBytes, "an OctoMap file"); !ok) {
    return ok.error();
  }
  const bool binary = std::filesystem::path(path).extension() == ".bt";
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::kIo, path + ": cannot open");
  const Result<Header> header = read_header(in, path, binary);
  if (!header) return header.error();
  auto impl = std::make_unique<Impl>();
  {
    const CerrCapture capture;
    try {
      in.clear();
      in.seekg(0);
      if (binary) {
        impl->tree = std::make_unique<octomap::OcTree>(header->resolution);
        if (!impl->tree->readBinary(in)) {
          const long long read_nodes = static_cast<long long>(impl->tree->size());
          if (read_nodes != header->size) {
            return make_error(ErrorCode::kInvalidInput,
                              path + ": truncated or corrupt OctoMap: the header announces " +
                                  std::to_string(header->size) + " nodes, the data holds " +
                                  std::to_string(read_nodes));
          }
          return make_error(ErrorCode::kInvalidInput,
                            path + ": liboctomap cannot read the tree (" + capture.text() + ")");
        }
      } else {
        std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
        auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
        if (tree == nullptr) {
          return make_error(ErrorCode::kInvalidInput,
                            path + ": liboctomap cannot read the tree (" + capture.text() + ")");
        }
        // The tree changes owner: `tree` is `any`'s pointer, now held by impl->tree.
        impl->tree.reset(tree);
        static_cast<void>(any.release());
      }
    } catch (const std::exception& e) {
      return make_error(ErrorCode::kInvalidInput,
                        path + ": liboctomap cannot read the tree (" + e.what() + ")");
    }
  }
  const long long read_nodes = static_cast<long long>(impl->tree->size());
  if (read_nodes != header->size || in.bad() || (in.fail() && !in.eof()) ||
      (in.eof() && read_nodes != header->size)) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": truncated or corrupt OctoMap: the header announces " +
                          std::to_string(header->size) + " nodes, the data holds " +
                          std::to_string(read_nodes));
  }
  // A stream that ran out while reading the last nodes leaves them zero: refuse that too.
  if (in.fail() && header->size > 0) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": truncated OctoMap: the data ends before its " +
                          std::to_string(header->size) + " nodes are read");
  }
  return OctomapTree(std::move(impl));
}

double OctomapTree::resolution() const { return impl_->tree->getResolution(); }
std::size_t OctomapTree::node_count() const { return impl_->tree->size(); }
std::size_t OctomapTree::leaf_count() const { return impl_->tree->getNumLeafNodes(); }

CityBox OctomapTree::box() const {
  CityBox b;
  if (impl_->tree->size() == 0) return b;
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  impl_->tree->getMetricMin(x0, y0, z0);
  impl_->tree->getMetricMax(x1, y1, z1);
  b.add({x0, y0, z0});
  b.add({x1, y1, z1});
  return b;
}

OccupancyMap OctomapTree::resample(const LatticeGeometry& g, const Vec3& tree_offset,
                                   const OctomapResampleOptions& options,
                                   std::map<std::string, long long>* counts) const {
  enum : std::uint8_t { kUnknown = 0, kKnownFree = 1, kKnownOccupied = 2 };
  std::vector<std::uint8_t> state(g.node_count(), kUnknown);
  const octomap::OcTree& tree = *impl_->tree;
  const double threshold = options.occupancy_threshold.value_or(tree.getOccupancyThres());
  const Vec3 origin_tree = g.origin + tree_offset;  // node (0, 0, 0) in tree coordinates
  const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
  std::size_t leaves = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if ((++leaves & 1023) == 0 && stop_requested(options.stop, "OctoMap resampling")) break;
    const double half = 0.5 * it.getSize();
    const Vec3 centre(it.getX(), it.getY(), it.getZ());
    std::array<int, 3> lo{}, hi{};
    bool overlaps = true;
    for (int a = 0; a < 3; ++a) {
      const double r = g.resolution[a];
      const double bmin = (centre[a] - half - origin_tree[a]) / r;
      const double bmax = (centre[a] + half - origin_tree[a]) / r;
      // Cells [i - 1/2, i + 1/2] overlapping (bmin, bmax) by a positive length.
      lo[std::size_t(a)] = std::max(0, int(std::floor(bmin - 0.5)) + 1);
      hi[std::size_t(a)] = std::min(sizes[std::size_t(a)] - 1, int(std::ceil(bmax + 0.5)) - 1);
      if (bmax < -1.0 || bmin > sizes[std::size_t(a)] + 1.0 ||
          lo[std::size_t(a)] > hi[std::size_t(a)]) {
        overlaps = false;
      }
    }
    if (!overlaps) continue;
    const bool occupied = it->getOccupancy() > threshold;
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) {
          std::uint8_t& s = state[g.id({i, j, k})];
          s = std::max<std::uint8_t>(s, occupied ? kKnownOccupied : kKnownFree);
        }
      }
    }
  }
  OccupancyMap map(g);
  long long n_occupied = 0, n_free = 0, n_unknown = 0;
  for (NodeId id = 0; id < NodeId(state.size()); ++id) {
    switch (state[id]) {
      case kKnownOccupied:
        map.set_label(id, Label::kBuilding);
        ++n_occupied;
        break;
      case kKnownFree:
        ++n_free;
        break;
      default:
        if (options.unknown_is_occupied) map.set_label(id, Label::kOther);
        ++n_unknown;
    }
  }
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) map.set_terrain_elevation(i, j, g.origin.z());
  }
  if (counts != nullptr) {
    (*counts)["occupied"] = n_occupied;
    (*counts)["free"] = n_free;
    (*counts)["unknown"] = n_unknown;
  }
  return map;
}

}  // namespace corridor::city
