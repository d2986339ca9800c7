#include "corridor/baseline/movingai.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>

#include "corridor/core/files.h"
#include "corridor/core/text.h"

namespace corridor::baseline {
namespace {

constexpr std::size_t kMaxFields = 16;  // more than any line needs: the rest is only counted

// One line split into fields; `count` may exceed kMaxFields (the extra fields are not kept).
struct Fields {
  std::array<std::string_view, kMaxFields> field;
  std::size_t count = 0;
};

bool is_separator(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

Fields split(std::string_view line) {
  Fields fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t begin = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (fields.count < kMaxFields) fields.field[fields.count] = line.substr(begin, i - begin);
    ++fields.count;
  }
  return fields;
}

// Non-blank lines with their 1-based numbers; a trailing carriage return is dropped.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // The next non-blank line, or false at the end of the text.
  bool next(std::string_view& line) {
    while (position_ < text_.size()) {
      std::size_t end = text_.find('\n', position_);
      if (end == std::string_view::npos) end = text_.size();
      line = text_.substr(position_, end - position_);
      position_ = end + 1;
      ++number_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      for (char c : line) {
        if (!is_separator(c)) return true;
      }
    }
    return false;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  int number_ = 0;
};

// A field as a message shows it: quoted, shortened, control and non-ASCII bytes escaped.
std::string quoted(std::string_view text) { return "'" + escaped_excerpt(text, 40) + "'"; }

std::string where(const std::string& source, int line) {
  return source + ":" + std::to_string(line) + ": ";
}

Error invalid(const std::string& source, int line, const std::string& message) {
  return make_error(ErrorCode::kInvalidInput, where(source, line) + message);
}

bool parse_integer(std::string_view text, std::int64_t& value) {
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && stop == end;
}

bool parse_number(std::string_view text, double& value) {
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && stop == end && std::isfinite(value);
}

// An integer coordinate in [0, size) into `out`, or the error naming it.
Status parse_coordinate(std::string_view text, int size, const char* name,
                        const std::string& source, int line, int& out) {
  std::int64_t value = 0;
  if (!parse_integer(text, value) || value < 0 || value >= size) {
    return invalid(source, line,
                   std::string("expected an integer ") + name + " in [0, " + std::to_string(size) +
                       "), got " + quoted(text));
  }
  out = int(value);
  return Ok{};
}

// The fields of a record line, which must have `count` of them (`layout` names them: "'x y z' (a
// blocked voxel)"), or the error naming the line.
Result<Fields> record_fields(std::string_view line, std::size_t count, const char* layout,
                             const std::string& source, int number) {
  Fields fields = split(line);
  if (fields.count != count) {
    return invalid(source, number,
                   "expected " + std::to_string(count) + " fields " + layout + ", got " +
                       std::to_string(fields.count) + ": " + quoted(line));
  }
  return fields;
}

// The first coordinates.size() fields as integer coordinates, field f into *coordinates[f] in
// [0, limits[f % 3]) and named names[f] in the error.
Status parse_coordinates(const Fields& fields, std::span<int* const> coordinates,
                         const std::array<int, 3>& limits, std::span<const char* const> names,
                         const std::string& source, int line) {
  for (std::size_t f = 0; f < coordinates.size(); ++f) {
    if (Status s = parse_coordinate(fields.field[f], limits[f % 3], names[f], source, line,
                                    *coordinates[f]);
        !s) {
      return s;
    }
  }
  return Ok{};
}

std::string index_text(const NodeIndex& n) {
  return "(" + std::to_string(n.i) + ", " + std::to_string(n.j) + ", " + std::to_string(n.k) + ")";
}

// The largest published MovingAI 3D maps (Warframe) are ~30 MB and their scenarios ~1 MB; a
// regular file above these caps is refused unread, a FIFO or device (/dev/zero) at once.
constexpr std::size_t kMaxMapBytes = std::size_t(512) << 20;
constexpr std::size_t kMaxScenarioBytes = std::size_t(256) << 20;

}  // namespace

Result<VoxelGrid> parse_movingai_map(std::string_view text, const std::string& source,
                                     std::uint64_t max_voxels) {
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line)) {
    return invalid(source, lines.number() + 1,
                   "expected the header 'voxel X Y Z', got the end of the file");
  }
  const Fields header = split(line);
  if (header.count != 4 || header.field[0] != "voxel") {
    return invalid(source, lines.number(),
                   "expected the header 'voxel X Y Z', got " + quoted(line));
  }
  NodeIndex size;
  int* sizes[3] = {&size.i, &size.j, &size.k};
  for (int axis = 0; axis < 3; ++axis) {
    std::int64_t value = 0;
    const std::string_view field = header.field[std::size_t(axis) + 1];
    if (!parse_integer(field, value) || value <= 0) {
      return invalid(source, lines.number(),
                     std::string("expected a positive integer ") + "XYZ"[axis] +
                         " in the header 'voxel X Y Z', got " + quoted(field));
    }
    if (std::uint64_t(value) > max_voxels || value > std::numeric_limits<int>::max() - 2) {
      return invalid(source, lines.number(),
                     std::string("map size ") + "XYZ"[axis] + " = " + std::string(field) +
                         " is larger than the limit of " + std::to_string(max_voxels) + " voxels");
    }
    *sizes[axis] = int(value);
  }
  auto grid = VoxelGrid::create(size, max_voxels);
  if (!grid) return invalid(source, lines.number(), grid.error().message);

  const std::array<int, 3> limits = {size.i, size.j, size.k};
  constexpr std::array<const char*, 3> kNames = {"x", "y", "z"};
  while (lines.next(line)) {
    const Result<Fields> fields =
        record_fields(line, 3, "'x y z' (a blocked voxel)", source, lines.number());
    if (!fields) return fields.error();
    NodeIndex voxel;
    const std::array<int*, 3> coordinates = {&voxel.i, &voxel.j, &voxel.k};
    if (Status s = parse_coordinates(*fields, coordinates, limits, kNames, source, lines.number());
        !s) {
      return s.error();
    }
    grid->set_blocked(voxel, true);
  }
  return grid;
}

Result<VoxelGrid> read_movingai_map(const std::string& path, std::uint64_t max_voxels) {
  auto text = read_regular_file(path, kMaxMapBytes, "a MovingAI map");
  if (!text) return text.error();
  return parse_movingai_map(*text, path, max_voxels);
}

Result<MovingAiScenario> parse_movingai_scenario(std::string_view text, const std::string& source,
                                                 const VoxelGrid& grid) {
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line)) {
    return invalid(source, lines.number() + 1, "expected 'version 1', got the end of the file");
  }
  const Fields version = split(line);
  double number = 0.0;
  if (version.count != 2 || version.field[0] != "version" ||
      !parse_number(version.field[1], number) || number != 1.0) {
    return invalid(source, lines.number(), "expected 'version 1', got " + quoted(line));
  }
  MovingAiScenario scenario;
  if (!lines.next(line)) {
    return invalid(source, lines.number() + 1,
                   "expected the map's file name, got the end of the file");
  }
  {
    // A problem line here means the map name is missing: say so rather than misread it.
    const Fields fields = split(line);
    bool numeric = fields.count == 8;
    for (std::size_t f = 0; numeric && f < 8; ++f) numeric = parse_number(fields.field[f], number);
    if (numeric) {
      return invalid(source, lines.number(),
                     "expected the map's file name, got a problem line " + quoted(line));
    }
    const std::size_t first = line.find_first_not_of(" \t\v\f");
    const std::size_t last = line.find_last_not_of(" \t\v\f\r");
    scenario.map_name = std::string(line.substr(first, last - first + 1));
  }

  const NodeIndex& size = grid.size();
  const std::array<int, 3> limits = {size.i, size.j, size.k};
  constexpr std::array<const char*, 6> kNames = {"sx", "sy", "sz", "gx", "gy", "gz"};
  while (lines.next(line)) {
    const Result<Fields> record =
        record_fields(line, 8, "'sx sy sz gx gy gz optimal_cost ratio'", source, lines.number());
    if (!record) return record.error();
    const Fields& fields = *record;
    MovingAiProblem problem;
    problem.line = lines.number();
    const std::array<int*, 6> coordinates = {&problem.start.i, &problem.start.j, &problem.start.k,
                                             &problem.goal.i,  &problem.goal.j,  &problem.goal.k};
    if (Status s = parse_coordinates(fields, coordinates, limits, kNames, source, lines.number());
        !s) {
      return s.error();
    }
    if (!parse_number(fields.field[6], problem.optimal_cost) || problem.optimal_cost < 0.0) {
      return invalid(source, lines.number(),
                     "expected a non-negative number optimal_cost, got " + quoted(fields.field[6]));
    }
    if (!parse_number(fields.field[7], problem.ratio)) {
      return invalid(source, lines.number(),
                     "expected a number ratio, got " + quoted(fields.field[7]));
    }
    if (grid.blocked(problem.start)) {
      return invalid(source, lines.number(),
                     "the start " + index_text(problem.start) + " is a blocked voxel of the map");
    }
    if (grid.blocked(problem.goal)) {
      return invalid(source, lines.number(),
                     "the goal " + index_text(problem.goal) + " is a blocked voxel of the map");
    }
    scenario.problems.push_back(problem);
  }
  return scenario;
}

Result<MovingAiScenario> read_movingai_scenario(const std::string& path, const VoxelGrid& grid) {
  auto text = read_regular_file(path, kMaxScenarioBytes, "a MovingAI scenario");
  if (!text) return text.error();
  return parse_movingai_scenario(*text, path, grid);
}

}  // namespace corridor::baseline
