#include "corridor/io/plan_io.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <sstream>
#include <string_view>
#include <vector>

#include "corridor/core/files.h"
#include "corridor/core/mode_descriptor.h"
#include "corridor/core/strict_json.h"
#include "corridor/core/text.h"

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;

// Refuse files larger than this unread, and deeper nesting than kMaxNesting. A plan node is about
// 2 KB of JSON, so 64 MiB holds 30,000 nodes (paths of a few hundred are usual); nlohmann-json
// needs at most ~16 bytes of memory per byte of JSON (a list of empty lists), which bounds a
// hostile file to ~1 GB (a 250 MB plan took over 4 GB: issue 12).
constexpr std::streamoff kMaxPlanBytes = std::streamoff(64) << 20;
constexpr int kMaxNesting = 32;

// ":line:column" of the 1-based byte `byte` of `text` (nlohmann-json counts bytes from 1).
std::string position(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte > 0 ? byte - 1 : 0, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string format_double(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

Json matrix_json(const Mat6& m) {
  Json rows = Json::array();
  for (int r = 0; r < 6; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 6; ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json vec3_json(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// A guidance reference as its mode's plan-file object: the descriptor's fields in their order
// (core/mode_descriptor.h; wall following's "wall" object of docs/formats.md).
Json reference_json(const GuidanceReference& reference) {
  Json j = Json::object();
  for (const GuidanceReferenceField& field : descriptor(reference.mode()).plan_fields) {
    if (field.count == 1) {
      j[std::string(field.key)] = reference.value(field.offset);
      continue;
    }
    Json list = Json::array();
    for (std::size_t i = 0; i < field.count; ++i) list.push_back(reference.value(field.offset + i));
    j[std::string(field.key)] = std::move(list);
  }
  return j;
}

// The keys of a plan node: the fixed ones and the plan key of every registered guidance mode
// that has a reference.
const std::vector<std::string_view>& node_keys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> out{"index",    "position", "t_s", "navigation",
                                      "guidance", "P",        "E",   "lat_lon"};
    for (int m = 0; m < kGuidanceModeCount; ++m) {
      const std::string_view key = descriptor(GuidanceMode(m)).plan_key;
      if (!key.empty()) out.push_back(key);
    }
    return out;
  }();
  return keys;
}

Json node_json(const PlanNode& node) {
  Json j;
  j["index"] = Json::array({node.index.i, node.index.j, node.index.k});
  j["position"] = vec3_json(node.position);
  j["t_s"] = node.t_s;
  j["navigation"] = node.navigation ? Json(std::string(to_string(*node.navigation))) : Json();
  j["guidance"] = node.guidance ? Json(std::string(to_string(*node.guidance))) : Json();
  j["P"] = matrix_json(node.P);
  j["E"] = matrix_json(node.E);
  if (node.guidance_reference) {
    const std::string_view key = descriptor(node.guidance_reference->mode()).plan_key;
    if (!key.empty()) j[std::string(key)] = reference_json(*node.guidance_reference);
  }
  if (node.lat_lon) j["lat_lon"] = Json::array({node.lat_lon->x(), node.lat_lon->y()});
  return j;
}

Json georeference_json(const Georeference& g) {
  return {{"crs", g.crs},
          {"origin_crs", vec3_json(g.origin_crs)},
          {"origin_lat_lon_h", vec3_json(g.origin_lat_lon_h)},
          {"height_datum", g.height_datum},
          {"local_frame", std::string(to_string(g.local_frame))}};
}

Json path_json(const PlanPath& path) {
  Json nodes = Json::array();
  for (const PlanNode& node : path.nodes) nodes.push_back(node_json(node));
  return {{"cost_m3", path.cost_m3}, {"length_m", path.length_m}, {"nodes", std::move(nodes)}};
}

// Why `m` is not a covariance (symmetric positive semi-definite, within rounding), or empty.
// Symmetry: |m_rc - m_cr| <= 1e-9 max|m|; eigenvalues of the symmetric part >= -1e-9 of the
// largest magnitude: the writer's matrices pass with a margin of millions of ulps.
std::string covariance_problem(const Mat6& m) {
  constexpr double kTolerance = 1e-9;
  const double scale = m.cwiseAbs().maxCoeff();
  if (scale == 0.0) return {};
  for (int r = 0; r < 6; ++r) {
    for (int c = r + 1; c < 6; ++c) {
      if (std::abs(m(r, c) - m(c, r)) > kTolerance * scale) {
        return "not symmetric: [" + std::to_string(r) + "][" + std::to_string(c) +
               "] = " + format_double(m(r, c)) + " but [" + std::to_string(c) + "][" +
               std::to_string(r) + "] = " + format_double(m(c, r));
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(0.5 * (m + m.transpose()),
                                                  Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) return "its eigenvalues could not be computed";
  const double smallest = eigen.eigenvalues().minCoeff();
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  if (smallest < -kTolerance * largest) {
    return "not positive semi-definite: smallest eigenvalue " + format_double(smallest) +
           " (largest " + format_double(largest) + ")";
  }
  return {};
}

// nlohmann-json keeps one value of a repeated key silently; a plan file with "status" twice is
// ambiguous, so the reader refuses it like the scenario reader refuses repeated YAML keys. This
// SAX pass builds nothing: it tracks the key path and each open object's keys.
class RepeatedKeyFinder final : public nlohmann::json_sax<Json> {
 public:
  // The path of the first repeated key ("raw.nodes[3].t_s"), empty when none.
  const std::string& repeated() const { return repeated_; }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    value();
    frames_.push_back({true, {}, {}, 0});
    return true;
  }
  bool key(string_t& name) override {
    Frame& top = frames_.back();
    if (!top.keys.insert(name).second) {
      top.key = name;
      repeated_ = path();
      return false;
    }
    top.key = name;
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    value();
    frames_.push_back({false, {}, {}, 0});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t count;  // arrays: values seen so far
  };
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().count;
    return true;
  }
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.object) {
        if (!out.empty()) out += '.';
        out += escaped_excerpt(f.key, 60);
      } else {
        out += "[" + std::to_string(f.count - 1) + "]";
      }
    }
    return out;
  }
  std::vector<Frame> frames_;
  std::string repeated_;
};

// Strict reading (core/strict_json.h) of the plan's own values.
class Reader : public StrictJsonReader<Json> {
 public:
  using StrictJsonReader::StrictJsonReader;

  Mat6 matrix(const Json* v, const std::string& key) {
    Mat6 out = Mat6::Zero();
    if (v == nullptr) return out;
    if (!v->is_array() || v->size() != 6) {
      fail(key, "a 6 x 6 matrix (list of 6 rows)");
      return out;
    }
    for (int r = 0; r < 6; ++r) {
      std::array<double, 6> row{};
      if (!numbers(&(*v)[std::size_t(r)], key + "[" + std::to_string(r) + "]", row,
                   "a row of 6 numbers")) {
        return out;
      }
      for (int c = 0; c < 6; ++c) out(r, c) = row[std::size_t(c)];
    }
    return out;
  }

  // [lat, lon] in WGS84 degrees: latitude in [-90, 90], longitude in [-180, 180].
  Vec2 lat_lon_pair(const Json* v, const std::string& key) {
    Vec2 out = Vec2::Zero();
    if (!numbers(v, key, std::span<double>(out.data(), 2), "[latitude, longitude] in degrees")) {
      return out;
    }
    if (!failed() && (std::abs(out.x()) > 90.0 || std::abs(out.y()) > 180.0)) {
      fail(key, "a latitude in [-90, 90] and a longitude in [-180, 180]");
    }
    return out;
  }

  std::optional<Georeference> georeference(const Json* v, const std::string& key) {
    if (v == nullptr) return std::nullopt;
    if (!object(*v, key,
                {"crs", "origin_crs", "origin_lat_lon_h", "height_datum", "local_frame"})) {
      return std::nullopt;
    }
    Georeference g;
    g.crs = text(member(*v, key, "crs"), join(key, "crs"));
    g.origin_crs = vec3(member(*v, key, "origin_crs"), join(key, "origin_crs"));
    g.origin_lat_lon_h = vec3(member(*v, key, "origin_lat_lon_h"), join(key, "origin_lat_lon_h"));
    if (!failed() &&
        (std::abs(g.origin_lat_lon_h.x()) > 90.0 || std::abs(g.origin_lat_lon_h.y()) > 180.0)) {
      fail(join(key, "origin_lat_lon_h"), "a latitude in [-90, 90] and a longitude in [-180, 180]");
    }
    g.height_datum = text(member(*v, key, "height_datum"), join(key, "height_datum"));
    const std::string frame = text(member(*v, key, "local_frame"), join(key, "local_frame"));
    if (!failed()) {
      if (const auto f = parse_local_frame(frame)) {
        g.local_frame = *f;
      } else {
        fail(join(key, "local_frame"),
             "\"crs\" or \"enu\", got '" + escaped_excerpt(frame, 40) + "'");
      }
    }
    if (!failed() && g.crs.empty()) fail(join(key, "crs"), "a CRS name such as EPSG:7415");
    return g;
  }

  // A 6 x 6 matrix that must be a covariance.
  Mat6 covariance(const Json* v, const std::string& key) {
    Mat6 m = matrix(v, key);
    if (v == nullptr || failed()) return m;
    if (const std::string problem = covariance_problem(m); !problem.empty()) {
      fail(key, "a covariance (symmetric positive semi-definite 6 x 6 matrix), " + problem);
    }
    return m;
  }

  template <class Mode, class Parse>
  std::optional<Mode> mode(const Json* v, const std::string& key, Parse parse, bool first) {
    if (v == nullptr || v->is_null()) {
      if (!first) fail(key, "a mode name (only the first node has none)");
      return std::nullopt;
    }
    const std::string name = text(v, key);
    if (failed()) return std::nullopt;
    const auto m = parse(name);
    if (!m) fail(key, "a known mode name, got '" + name + "'");
    return m;
  }

  // A guidance reference from its mode's plan-file object (the descriptor's fields; an optional
  // field that is absent leaves its values 0).
  GuidanceReference reference(const Json& object, const std::string& where, GuidanceMode mode) {
    const std::span<const GuidanceReferenceField> fields = descriptor(mode).plan_fields;
    std::vector<std::string_view> keys;
    for (const GuidanceReferenceField& field : fields) keys.push_back(field.key);
    only_keys(object, where, keys);
    std::array<double, GuidanceReference::kCapacity> values{};
    std::size_t size = 0;
    for (const GuidanceReferenceField& field : fields) {
      if (std::size_t(field.offset) + field.count > values.size()) continue;  // a broken descriptor
      size = std::max(size, std::size_t(field.offset) + field.count);
      const std::string key(field.key);
      const Json* v = member(object, where, key.c_str(), field.required);
      if (v == nullptr) continue;
      const std::string at = join(where, key);
      if (field.count == 1) {
        values[field.offset] = number(v, at);
      } else {
        numbers(v, at, std::span<double>(values.data() + field.offset, field.count),
                "a list of " + std::to_string(field.count) + " numbers");
      }
    }
    return GuidanceReference(mode, std::span<const double>(values.data(), size));
  }

  PlanNode node(const Json& j, const std::string& where, bool first) {
    PlanNode n;
    if (!object(j, where, node_keys())) return n;
    const Json* index = member(j, where, "index");
    if (index != nullptr) {
      const auto in_range = [](const Json& x) {
        return x.is_number_unsigned() && x.get<std::uint64_t>() <= std::uint64_t(INT_MAX);
      };
      if (!index->is_array() || index->size() != 3 || !in_range((*index)[0]) ||
          !in_range((*index)[1]) || !in_range((*index)[2])) {
        fail(join(where, "index"), "a list of 3 integers in [0, 2147483647]");
      } else {
        n.index = {(*index)[0].get<int>(), (*index)[1].get<int>(), (*index)[2].get<int>()};
      }
    }
    n.position = vec3(member(j, where, "position"), join(where, "position"));
    n.t_s = number(member(j, where, "t_s"), join(where, "t_s"));
    n.navigation = mode<NavigationMode>(member(j, where, "navigation", !first),
                                        join(where, "navigation"), parse_navigation_mode, first);
    n.guidance = mode<GuidanceMode>(member(j, where, "guidance", !first), join(where, "guidance"),
                                    parse_guidance_mode, first);
    n.P = covariance(member(j, where, "P"), join(where, "P"));
    n.E = covariance(member(j, where, "E"), join(where, "E"));
    for (int m = 0; m < kGuidanceModeCount; ++m) {
      const std::string key(descriptor(GuidanceMode(m)).plan_key);
      if (key.empty()) continue;
      const Json* object = member(j, where, key.c_str(), false);
      if (object == nullptr) continue;
      if (n.guidance_reference) {
        fail(join(where, key), "one guidance reference per node (the node has another)");
      } else if (!object->is_object()) {
        fail(join(where, key), "an object");
      } else {
        n.guidance_reference = reference(*object, join(where, key), GuidanceMode(m));
      }
    }
    if (const Json* lat_lon = member(j, where, "lat_lon", false)) {
      n.lat_lon = lat_lon_pair(lat_lon, join(where, "lat_lon"));
    }
    return n;
  }

  PlanPath path(const Json* j, const std::string& where) {
    PlanPath p;
    if (j == nullptr) return p;
    if (!object(*j, where, {"cost_m3", "length_m", "nodes"})) return p;
    p.cost_m3 = number(member(*j, where, "cost_m3"), join(where, "cost_m3"));
    p.length_m = number(member(*j, where, "length_m"), join(where, "length_m"));
    const Json* nodes = member(*j, where, "nodes");
    if (nodes == nullptr) return p;
    if (!nodes->is_array()) {
      fail(join(where, "nodes"), "a list of nodes");
      return p;
    }
    for (std::size_t i = 0; i < nodes->size() && !failed(); ++i) {
      p.nodes.push_back(
          node((*nodes)[i], join(where, "nodes") + "[" + std::to_string(i) + "]", i == 0));
    }
    return p;
  }

  ReplanOrigin replan_origin(const Json& j) {
    ReplanOrigin o;
    if (!object(j, "replan", {"from_node", "from_t_s", "observations", "C", "kept", "deadline"})) {
      return o;
    }
    o.from_node = std::size_t(count(member(j, "replan", "from_node"), "replan.from_node"));
    o.from_t_s = number(member(j, "replan", "from_t_s"), "replan.from_t_s");
    if (!failed() && o.from_t_s < 0.0) fail("replan.from_t_s", "a time >= 0 s");
    if (const Json* list = member(j, "replan", "observations")) {
      if (!list->is_array()) {
        fail("replan.observations", "a list of event texts");
      } else {
        for (std::size_t i = 0; i < list->size() && !failed(); ++i) {
          o.observations.push_back(
              text(&(*list)[i], "replan.observations[" + std::to_string(i) + "]"));
        }
      }
    }
    o.C = matrix(member(j, "replan", "C"), "replan.C");
    o.kept = text(member(j, "replan", "kept"), "replan.kept");
    if (!failed() && o.kept != "kept" && o.kept != "replanned") {
      fail("replan.kept", "\"kept\" or \"replanned\", got '" + escaped_excerpt(o.kept, 40) + "'");
    }
    if (const Json* d = member(j, "replan", "deadline", false); d != nullptr && !failed()) {
      o.deadline = deadline(*d);
    }
    return o;
  }

  DeadlineSummary deadline(const Json& j) {
    DeadlineSummary d;
    const char* where = "replan.deadline";
    if (!object(j, where, {"ms", "expansions", "outcome", "factor", "passes", "expanded"})) {
      return d;
    }
    d.ms = number(member(j, where, "ms"), "replan.deadline.ms");
    if (!failed() && !(d.ms >= 0.0)) fail("replan.deadline.ms", "a time >= 0 ms");
    d.expansions = count(member(j, where, "expansions"), "replan.deadline.expansions");
    d.outcome = text(member(j, where, "outcome"), "replan.deadline.outcome");
    if (!failed() && d.outcome != "plan" && d.outcome != "prepared" && d.outcome != "no_path" &&
        d.outcome != "descent" && d.outcome != "none") {
      fail("replan.deadline.outcome",
           "\"plan\", \"prepared\", \"no_path\", \"descent\" or \"none\", got '" +
               escaped_excerpt(d.outcome, 40) + "'");
    }
    if (const Json* f = member(j, where, "factor", false); f != nullptr && !failed()) {
      d.factor = number(f, "replan.deadline.factor");
      if (!failed() && !(*d.factor >= 1.0)) fail("replan.deadline.factor", "a factor >= 1");
    }
    d.passes = std::size_t(count(member(j, where, "passes"), "replan.deadline.passes"));
    d.expanded = count(member(j, where, "expanded"), "replan.deadline.expanded");
    return d;
  }

  ContingencySummary contingency(const Json& j) {
    ContingencySummary c;
    if (!object(j, "contingency", {"fallback_share", "tolerance", "candidates"})) return c;
    c.fallback_share =
        number(member(j, "contingency", "fallback_share"), "contingency.fallback_share");
    if (!failed() && !(c.fallback_share >= 0.0 && c.fallback_share <= 1.0)) {
      fail("contingency.fallback_share", "a share in [0, 1]");
    }
    c.tolerance = number(member(j, "contingency", "tolerance"), "contingency.tolerance");
    if (!failed() && !(c.tolerance >= 0.0)) fail("contingency.tolerance", "a tolerance >= 0");
    c.candidates =
        std::size_t(count(member(j, "contingency", "candidates"), "contingency.candidates"));
    return c;
  }
};

}  // namespace

std::string plan_to_json(const Plan& plan, const PlanWriteOptions& options) {
  Json j;
  j["format"] = kPlanFormat;
  j["scenario"] = plan.scenario;
  j["modes"] = plan.modes;
  j["execution_model"] = std::string(to_string(plan.execution_model));
  if (plan.georeference) j["georeference"] = georeference_json(*plan.georeference);
  j["status"] = std::string(to_string(plan.status));
  if (!plan.message.empty()) j["message"] = plan.message;
  j["cost_m3"] = plan.smoothed.cost_m3;
  j["length_m"] = plan.smoothed.length_m;
  j["raw"] = path_json(plan.raw);
  j["smoothed"] = path_json(plan.smoothed);
  j["stats"] = {{"expanded", plan.stats.expanded},
                {"generated", plan.stats.generated},
                {"edges_evaluated", plan.stats.edges_evaluated},
                {"time_ms", options.record_time ? plan.stats.time_ms : 0.0},
                {"peak_bytes", plan.stats.peak_bytes}};
  // Only a bounded-suboptimal search states its bound: exact plans keep their bytes.
  if (plan.stats.suboptimality != 1.0) j["stats"]["suboptimality"] = plan.stats.suboptimality;
  // Likewise the multi-label search (issue 17) and the chance constraint: additive keys, written
  // only by the runs that use them.
  if (plan.stats.search != "single") {
    j["stats"]["search"] = plan.stats.search;
    j["stats"]["labels"] = plan.stats.labels;
    j["stats"]["max_labels_per_state"] = plan.stats.max_labels_per_state;
  }
  if (plan.stats.risk_limit) {
    j["stats"]["risk_limit"] = *plan.stats.risk_limit;
    if (plan.stats.risk_bound) j["stats"]["risk_bound"] = *plan.stats.risk_bound;
  }
  // Issue 18's blocks, only on plans that have them: every other plan keeps its bytes.
  if (plan.replan) {
    j["replan"] = {{"from_node", plan.replan->from_node},
                   {"from_t_s", plan.replan->from_t_s},
                   {"observations", plan.replan->observations},
                   {"C", matrix_json(plan.replan->C)},
                   {"kept", plan.replan->kept}};
    if (const auto& d = plan.replan->deadline) {
      Json block = {{"ms", d->ms},
                    {"expansions", d->expansions},
                    {"outcome", d->outcome},
                    {"passes", d->passes},
                    {"expanded", d->expanded}};
      if (d->factor) block["factor"] = *d->factor;
      j["replan"]["deadline"] = std::move(block);
    }
  }
  if (plan.contingency) {
    j["contingency"] = {{"fallback_share", plan.contingency->fallback_share},
                        {"tolerance", plan.contingency->tolerance},
                        {"candidates", plan.contingency->candidates}};
  }
  return j.dump(2) + "\n";
}

Status write_plan(const Plan& plan, const std::string& path, const PlanWriteOptions& options) {
  const std::string text = plan_to_json(plan, options);
  // Every plan corridor writes is one its own reader accepts (issue 12: a NaN once reached a
  // file as null). Checked on the bytes, so that a bug is a refusal to write, never a bad file.
  if (Result<Plan> reread = parse_plan(text, path); !reread) {
    return make_error(ErrorCode::kInternal,
                      "refusing to write a plan the plan reader refuses (a bug: please report): " +
                          reread.error().message);
  }
  return write_file_atomically(path, text);
}

Result<Plan> parse_plan(const std::string& json_text, const std::string& source) {
  if (json_text.size() > std::size_t(kMaxPlanBytes)) {
    return make_error(ErrorCode::kInvalidInput, source + ": the file is more than the " +
                                                    std::to_string(kMaxPlanBytes >> 20) +
                                                    " MiB a plan may have");
  }
  if (const std::size_t at = json_nesting_beyond(json_text, kMaxNesting); at != std::string::npos) {
    return make_error(ErrorCode::kInvalidInput, source + ": JSON nested deeper than " +
                                                    std::to_string(kMaxNesting) +
                                                    " levels at byte " + std::to_string(at) +
                                                    " (a plan nests 6): not a plan file");
  }
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: why";
    // the position is given as file:line:column like the scenario reader's, the reason kept.
    const std::string what = e.what();
    const std::size_t column = what.find(", column ");
    const std::size_t why = column == std::string::npos ? column : what.find(": ", column);
    const std::string reason = why == std::string::npos ? what : what.substr(why + 2);
    return make_error(
        ErrorCode::kInvalidInput,
        source + position(json_text, e.byte) + ": not valid JSON: " + escaped_excerpt(reason, 200));
  } catch (const Json::exception& e) {
    // A number beyond a double's range ("1e400") is thrown as out_of_range (406), not as
    // parse_error; found by fuzzing (docs/reliability.md). e.what() is "[json.exception...] why".
    return make_error(ErrorCode::kInvalidInput, not_valid_json(source, e.what()));
  }
  RepeatedKeyFinder repeated;
  try {
    Json::sax_parse(json_text, &repeated);
  } catch (const Json::exception&) {
    // The DOM parse above accepted the text; the SAX pass cannot find more than it did.
  }
  if (!repeated.repeated().empty()) {
    return make_error(ErrorCode::kInvalidInput, source + ": key '" + repeated.repeated() +
                                                    "': repeated (each key may appear once)");
  }
  Reader r(source);
  if (!j.is_object()) {
    return make_error(ErrorCode::kInvalidInput, source + ": expected a JSON object at top level");
  }
  r.only_keys(
      j, "",
      {"format", "scenario", "modes", "execution_model", "georeference", "status", "message",
       "cost_m3", "length_m", "raw", "smoothed", "stats", "replan", "contingency"});
  Plan plan;
  const std::string format = r.text(r.member(j, "", "format"), "format");
  if (!r.failed() && format != kPlanFormat) {
    r.fail("format", std::string("\"") + kPlanFormat + "\", got \"" + format + "\"");
  }
  plan.scenario = r.text(r.member(j, "", "scenario"), "scenario");
  plan.modes = r.text(r.member(j, "", "modes"), "modes");
  const std::string model = r.text(r.member(j, "", "execution_model"), "execution_model");
  if (const std::optional<ExecutionModelKind> kind = parse_execution_model(model)) {
    plan.execution_model = *kind;
  } else if (!r.failed()) {
    r.fail("execution_model", "paper or joint, got '" + model + "'");
  }
  plan.georeference = r.georeference(r.member(j, "", "georeference", false), "georeference");
  const std::string status = r.text(r.member(j, "", "status"), "status");
  if (status == "found") {
    plan.status = PlanStatus::kFound;
  } else if (status == "no_path") {
    plan.status = PlanStatus::kNoPath;
  } else if (status == "budget_exceeded") {
    plan.status = PlanStatus::kBudgetExceeded;
  } else if (!r.failed()) {
    r.fail("status", "found, no_path or budget_exceeded, got '" + status + "'");
  }
  plan.message = r.text(r.member(j, "", "message", false), "message");
  r.number(r.member(j, "", "cost_m3"), "cost_m3");
  r.number(r.member(j, "", "length_m"), "length_m");
  plan.raw = r.path(r.member(j, "", "raw"), "raw");
  plan.smoothed = r.path(r.member(j, "", "smoothed"), "smoothed");
  if (const Json* stats = r.member(j, "", "stats")) {
    if (!stats->is_object()) {
      r.fail("stats", "an object");
    } else {
      r.only_keys(
          *stats, "stats",
          {"expanded", "generated", "edges_evaluated", "time_ms", "peak_bytes", "suboptimality",
           "search", "labels", "max_labels_per_state", "risk_limit", "risk_bound"});
      plan.stats.expanded = r.count(r.member(*stats, "stats", "expanded"), "stats.expanded");
      plan.stats.generated = r.count(r.member(*stats, "stats", "generated"), "stats.generated");
      plan.stats.edges_evaluated =
          r.count(r.member(*stats, "stats", "edges_evaluated", false), "stats.edges_evaluated");
      plan.stats.time_ms = r.number(r.member(*stats, "stats", "time_ms"), "stats.time_ms");
      plan.stats.peak_bytes = r.count(r.member(*stats, "stats", "peak_bytes"), "stats.peak_bytes");
      if (const Json* w = r.member(*stats, "stats", "suboptimality", false)) {
        plan.stats.suboptimality = r.number(w, "stats.suboptimality");
      }
      if (const Json* kind = r.member(*stats, "stats", "search", false)) {
        plan.stats.search = r.text(kind, "stats.search");
        if (plan.stats.search != "single" && plan.stats.search != "pareto") {
          r.fail("stats.search", "single or pareto, got '" + plan.stats.search + "'");
        }
      }
      if (const Json* n = r.member(*stats, "stats", "labels", false)) {
        plan.stats.labels = r.count(n, "stats.labels");
      }
      if (const Json* n = r.member(*stats, "stats", "max_labels_per_state", false)) {
        plan.stats.max_labels_per_state = r.count(n, "stats.max_labels_per_state");
      }
      if (const Json* x = r.member(*stats, "stats", "risk_limit", false)) {
        plan.stats.risk_limit = r.number(x, "stats.risk_limit");
      }
      if (const Json* x = r.member(*stats, "stats", "risk_bound", false)) {
        plan.stats.risk_bound = r.number(x, "stats.risk_bound");
      }
    }
  }
  if (const Json* replan = r.member(j, "", "replan", false); replan != nullptr && !r.failed()) {
    plan.replan = r.replan_origin(*replan);
  }
  if (const Json* c = r.member(j, "", "contingency", false); c != nullptr && !r.failed()) {
    plan.contingency = r.contingency(*c);
  }
  if (r.failed()) return make_error(ErrorCode::kInvalidInput, r.error());
  return plan;
}

Result<Plan> read_plan(const std::string& path) {
  auto text = read_regular_file(path, std::size_t(kMaxPlanBytes), "a plan");
  if (!text) return text.error();
  if (text->empty()) return make_error(ErrorCode::kInvalidInput, path + ": the file is empty");
  return parse_plan(*text, path);
}

}  // namespace corridor
