// Strict reading of YAML files written by people: the building blocks of the scenario reader.
//
// yaml-cpp converts leniently (a quoted "3" reads as a number, `.nan` as NaN, an unknown key is
// simply never looked at, a duplicate key silently loses). The readers here refuse all of that
// and say where, so that a typo in a scenario file never turns into a plan on a guess.
//
// Errors are sticky: the first one is kept and every later read becomes a no-op, so a reader can
// be written as a straight sequence of reads followed by one check (and no exceptions are needed).
// Every message is one line: "<source>:<line>:<col>: key '<path>': <what>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/problem/parameter_ranges.h"

namespace corridor::yaml {

// The accepted range of a number (corridor/problem/parameter_ranges.h: one table for the reader
// and for validate()).
using Bound = ParameterRange;

inline constexpr Bound kAnyFinite{};
inline constexpr Bound kPositive{0.0, 1e308, true, false, "> 0"};
inline constexpr Bound kNonNegative{0.0, 1e308, false, false, ">= 0"};

// "got ..." text for a node: a scalar as written (quoted if it was quoted, cut to a short
// printable excerpt), or what kind of node it is.
std::string describe(const YAML::Node& node);

// Replaces control characters and cuts `text` to at most `max_bytes` (on a UTF-8 boundary), so
// that echoing user input never breaks a one-line message.
std::string printable_excerpt(std::string_view text, std::size_t max_bytes = 40);

// Refuses text that is not a plausible YAML document before yaml-cpp sees it: NUL or other
// control bytes, invalid UTF-8, and nesting deeper than `max_depth` (yaml-cpp's node builder
// recurses once per level). The depth is estimated from brackets and indentation without
// parsing; it may overestimate for odd layouts but never underestimates flow nesting.
// `source` names the text in messages.
Status check_text(std::string_view text, const std::string& source, int max_depth);

// Estimated nesting depth of the deepest point of `text`, and where it is (1-based). Exposed for
// tests.
struct DepthEstimate {
  int depth = 0;
  int line = 1;
  int column = 1;
};
DepthEstimate estimate_nesting_depth(std::string_view text, int stop_above);

// The entries of one YAML map, checked against the keys the schema allows.
class Fields {
 public:
  Fields() = default;
  // YAML::Node (yaml-cpp 0.7) has no move constructor: taking it by value only added a copy.
  Fields(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {}

  // The value of `key`, or nullptr when the file does not have it.
  const YAML::Node* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }
  // The node of the key itself (for the mark of a null value), or nullptr.
  const YAML::Node* find_key(std::string_view key) const;

  // "vehicle.speed" for key "speed" of map "vehicle"; just the key at the top level.
  std::string path_of(std::string_view key) const;
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  friend class Reader;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<YAML::Node, YAML::Node>> entries_;  // key node, value node
};

// Reads values with the first-error-wins rule above.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  bool failed() const { return error_.has_value(); }
  const Error& error() const { return *error_; }

  // Records `what` about `path` at the node's position (the first error only).
  void fail(const YAML::Node& at, const std::string& path, const std::string& what);
  void fail_at(const YAML::Mark& mark, const std::string& message);
  // "<source>:<line>:<col>: " (or "<source>: " when the mark is unknown).
  std::string prefix(const YAML::Mark& mark) const;

  // `node` as a map whose keys must all be in `allowed`, without duplicates.
  Fields map(const YAML::Node& node, const std::string& path,
             std::initializer_list<std::string_view> allowed);
  // The map under `key` of `parent` (an empty Fields when absent).
  Fields map(const Fields& parent, std::string_view key,
             std::initializer_list<std::string_view> allowed);
  // The same with a list built at run time (the registered modes' keys).
  Fields map(const YAML::Node& node, const std::string& path,
             std::span<const std::string_view> allowed);
  Fields map(const Fields& parent, std::string_view key, std::span<const std::string_view> allowed);

  void require(const Fields& fields, std::string_view key);

  // Each reads `key` of `fields` into `out` when present and leaves `out` alone when absent.
  void number(const Fields& fields, std::string_view key, const Bound& bound, double& out);
  void number(const Fields& fields, std::string_view key, const Bound& bound,
              std::optional<double>& out);
  void integer(const Fields& fields, std::string_view key, long long lo, long long hi, int& out);
  void boolean(const Fields& fields, std::string_view key, bool& out);
  void string(const Fields& fields, std::string_view key, std::string& out);
  void vec3(const Fields& fields, std::string_view key, const Bound& bound, Vec3& out);
  template <std::size_t N>
  void numbers(const Fields& fields, std::string_view key, const Bound& bound,
               std::array<double, N>& out) {
    if (const YAML::Node* node = value_of(fields, key)) {
      numbers_node(*node, fields.path_of(key), bound, out.data(), N, fields.find_key(key));
    }
  }

  // The same on a node already found (list items). `mark_at` is where to point when the node
  // is null: yaml-cpp gives an empty value the position of whatever follows it, so the key's
  // position is the useful one.
  std::optional<double> number_node(const YAML::Node& node, const std::string& path,
                                    const Bound& bound, const YAML::Node* mark_at = nullptr);
  std::optional<long long> integer_node(const YAML::Node& node, const std::string& path,
                                        long long lo, long long hi,
                                        const YAML::Node* mark_at = nullptr);
  std::optional<std::string> string_node(const YAML::Node& node, const std::string& path,
                                         const YAML::Node* mark_at = nullptr);
  bool numbers_node(const YAML::Node& node, const std::string& path, const Bound& bound,
                    double* out, std::size_t count, const YAML::Node* mark_at = nullptr);
  std::optional<Vec3> vec3_node(const YAML::Node& node, const std::string& path, const Bound& bound,
                                const YAML::Node* mark_at = nullptr);
  // A list (possibly empty); reports and returns false for anything else.
  bool expect_list(const YAML::Node& node, const std::string& path, const char* of_what,
                   const YAML::Node* mark_at = nullptr);

  // The value of `key` (nullptr when absent or after an error). A null value (`key:` with
  // nothing after it) is returned too: the typed readers refuse it with a clear message.
  const YAML::Node* value_of(const Fields& fields, std::string_view key) const;

 private:
  std::string source_;
  std::optional<Error> error_;
};

}  // namespace corridor::yaml
