#include "yaml_fields.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <system_error>

namespace corridor::yaml {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// yaml-cpp's tags for the two kinds of untagged scalar: plain (`3.5`) and quoted (`"3.5"`).
constexpr std::string_view kPlainTag = "?";
constexpr std::string_view kQuotedTag = "!";

bool tagged_as_number(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == kPlainTag || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

// YAML 1.2 core-schema decimal numbers: [-+]? ( digits [. digits?] | . digits ) [e [-+]? digits].
// Hexadecimal, octal, sexagesimal and underscores are not accepted: no scenario needs them and
// every one of them has surprised someone.
bool is_decimal_syntax(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == s.size();
}

bool is_integer_syntax(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  if (i == s.size()) return false;
  return std::all_of(s.begin() + std::ptrdiff_t(i), s.end(), is_digit);
}

// YAML's spellings of infinity and NaN (and the bare words people try).
bool is_non_finite_spelling(std::string_view s) {
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  if (!s.empty() && s.front() == '.') s.remove_prefix(1);
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](char c) { return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
  return lower == "inf" || lower == "infinity" || lower == "nan";
}

std::string number_words(const Bound& bound) { return expected_number_words(bound); }

// An upper bound at the int limit is a storage limit, not part of the schema: not worth saying
// unless it is hit.
std::string integer_words(long long lo, long long hi) {
  if (hi >= std::numeric_limits<int>::max()) return "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (const std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

// Length of the UTF-8 sequence starting at `s[i]`, or 0 when it is not valid UTF-8 (overlong
// forms, surrogates and code points above U+10FFFF included).
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return std::uint8_t(s[k]); };
  const std::uint8_t b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t length = 0;
  std::uint32_t code = 0;
  if ((b0 & 0xE0) == 0xC0) {
    length = 2;
    code = b0 & 0x1Fu;
  } else if ((b0 & 0xF0) == 0xE0) {
    length = 3;
    code = b0 & 0x0Fu;
  } else if ((b0 & 0xF8) == 0xF0) {
    length = 4;
    code = b0 & 0x07u;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  constexpr std::uint32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

}  // namespace

std::string printable_excerpt(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const bool cut = text.size() > max_bytes;
  if (cut) {
    std::size_t end = max_bytes;
    while (end > 0 && (std::uint8_t(text[end]) & 0xC0) == 0x80) --end;  // keep whole characters
    text = text.substr(0, end);
  }
  out.reserve(text.size() + 3);
  for (const char c : text) out += (std::uint8_t(c) < 0x20 || c == 0x7F) ? '?' : c;
  if (cut) out += "...";
  return out;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  if (node.IsNull()) return "nothing (null)";
  if (node.IsScalar()) {
    const std::string text = printable_excerpt(node.Scalar());
    return node.Tag() == kQuotedTag ? "\"" + text + "\" (a quoted string)" : text;
  }
  if (node.IsSequence()) {
    return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
  }
  return "a map";
}

DepthEstimate estimate_nesting_depth(std::string_view text, int stop_above) {
  DepthEstimate worst;
  const auto note = [&](int depth, int line, std::size_t column) {
    if (depth > worst.depth) worst = {depth, line, int(column) + 1};
  };
  enum class Quote { kNone, kSingle, kDouble };
  Quote quote = Quote::kNone;
  std::vector<std::size_t> block_indents;  // indentation of the open block collections
  int block_depth = 0;                     // of the line where the current flow began
  int flow_depth = 0;
  std::ptrdiff_t block_scalar_indent = -1;  // >= 0 inside the content of a `|` or `>` scalar
  int line_number = 0;
  std::size_t line_start = 0;
  while (line_start <= text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = text.size();
    std::string_view line = text.substr(line_start, line_end - line_start);
    line_start = line_end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    const std::size_t indent = std::min(line.find_first_not_of(' '), line.size());
    const std::size_t first = line.find_first_not_of(" \t");
    const bool blank = first == std::string_view::npos || line[first] == '#';
    if (block_scalar_indent >= 0) {
      if (first == std::string_view::npos || std::ptrdiff_t(indent) > block_scalar_indent) continue;
      block_scalar_indent = -1;
    }

    std::size_t i = 0;
    if (quote == Quote::kNone && flow_depth == 0) {
      if (blank) continue;
      while (!block_indents.empty() && block_indents.back() > indent) block_indents.pop_back();
      if (block_indents.empty() || block_indents.back() < indent) block_indents.push_back(indent);
      // Compact nested collections ("- - item", "? key") open a level each on one line.
      int indicators = 0;
      i = indent;
      while (i < line.size() && (line[i] == '-' || line[i] == '?' || line[i] == ':') &&
             (i + 1 == line.size() || is_space(line[i + 1]))) {
        ++indicators;
        ++i;
        while (i < line.size() && is_space(line[i])) ++i;
      }
      block_depth = int(block_indents.size()) + indicators;
      note(block_depth, line_number, indent);
      if (worst.depth > stop_above) return worst;
    }

    char previous = '\0';     // last significant character on this line
    char token_first = '\0';  // first character of the current or last token
    std::size_t token_start = std::string_view::npos;
    std::size_t token_end = 0;
    bool at_token_start = true;
    for (; i < line.size(); ++i) {
      const char c = line[i];
      if (quote == Quote::kDouble) {
        if (c == '\\') {
          ++i;
        } else if (c == '"') {
          quote = Quote::kNone;
          previous = c;
        }
        continue;
      }
      if (quote == Quote::kSingle) {
        if (c == '\'') {
          if (i + 1 < line.size() && line[i + 1] == '\'') {
            ++i;
          } else {
            quote = Quote::kNone;
            previous = c;
          }
        }
        continue;
      }
      if (c == '#' && (i == 0 || is_space(line[i - 1]))) break;
      if (is_space(c)) {
        at_token_start = true;
        continue;
      }
      const bool starts_token = at_token_start;
      if (starts_token) {
        token_first = c;
        token_start = i;
      }
      token_end = i + 1;
      at_token_start = false;
      // Whether a node may begin here: after an indicator, a separator, or an anchor or tag.
      const bool node_may_start =
          starts_token && (previous == '\0' || previous == '[' || previous == '{' ||
                           previous == ',' || previous == ':' || previous == '-' ||
                           previous == '?' || token_first == '&' || token_first == '!');
      if ((c == '"' || c == '\'') && node_may_start) {
        quote = c == '"' ? Quote::kDouble : Quote::kSingle;
      } else if (c == '[' || c == '{') {
        // In flow context every bracket opens; in block context only one that starts a node
        // (`description: see [1` is a plain scalar).
        if (flow_depth > 0 || node_may_start) {
          ++flow_depth;
          note(block_depth + flow_depth, line_number, i);
          if (worst.depth > stop_above) return worst;
        }
      } else if ((c == ']' || c == '}') && flow_depth > 0) {
        --flow_depth;
      }
      previous = c;
      // In flow context a node may follow an indicator without a space ("[[1]]", "{a:[1]}").
      if (flow_depth > 0 && (c == '[' || c == '{' || c == ',' || c == ':')) at_token_start = true;
    }
    // A block scalar header (`|`, `>-`, `|2`...) at the end of a block line: the more indented
    // lines after it are text, not structure.
    if (quote == Quote::kNone && flow_depth == 0 && token_start != std::string_view::npos) {
      const std::string_view last = line.substr(token_start, token_end - token_start);
      if ((last.front() == '|' || last.front() == '>') &&
          std::all_of(last.begin() + 1, last.end(),
                      [](char c) { return c == '-' || c == '+' || is_digit(c); })) {
        block_scalar_indent = std::ptrdiff_t(indent);
      }
    }
    if (line_end == text.size()) break;
  }
  return worst;
}

Status check_text(std::string_view text, const std::string& source, int max_depth) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::uint8_t b = std::uint8_t(text[i]);
    const bool control = (b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7F;
    const std::size_t length = control ? 0 : utf8_sequence_length(text, i);
    if (length == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", unsigned(b));
      return make_error(ErrorCode::kInvalidInput,
                        source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                            ": not a text file: byte " + hex +
                            (control ? " is a control character" : " is not valid UTF-8") +
                            " (a scenario is a UTF-8 YAML text file)");
    }
    if (b == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += length;
  }
  const DepthEstimate depth = estimate_nesting_depth(text, max_depth);
  if (depth.depth > max_depth) {
    return make_error(ErrorCode::kInvalidInput,
                      source + ":" + std::to_string(depth.line) + ":" +
                          std::to_string(depth.column) + ": nesting deeper than " +
                          std::to_string(max_depth) +
                          " levels: a scenario needs only a few (refused before parsing)");
  }
  return Ok{};
}

// --- Fields ----------------------------------------------------------------------------------

const YAML::Node* Fields::find(std::string_view key) const {
  for (const auto& [k, v] : entries_) {
    if (k.Scalar() == key) return &v;
  }
  return nullptr;
}

const YAML::Node* Fields::find_key(std::string_view key) const {
  for (const auto& [k, v] : entries_) {
    if (k.Scalar() == key) return &k;
  }
  return nullptr;
}

std::string Fields::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

// --- Reader ----------------------------------------------------------------------------------

std::string Reader::prefix(const YAML::Mark& mark) const {
  if (mark.is_null() || mark.line < 0) return source_ + ": ";
  return source_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) +
         ": ";
}

void Reader::fail_at(const YAML::Mark& mark, const std::string& message) {
  if (failed()) return;
  error_ = make_error(ErrorCode::kInvalidInput, prefix(mark) + message);
}

void Reader::fail(const YAML::Node& at, const std::string& path, const std::string& what) {
  fail_at(at.IsDefined() ? at.Mark() : YAML::Mark::null_mark(), "key '" + path + "': " + what);
}

Fields Reader::map(const YAML::Node& node, const std::string& path,
                   std::initializer_list<std::string_view> allowed) {
  return map(node, path, std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

Fields Reader::map(const Fields& parent, std::string_view key,
                   std::initializer_list<std::string_view> allowed) {
  return map(parent, key, std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

Fields Reader::map(const YAML::Node& node, const std::string& path,
                   std::span<const std::string_view> allowed) {
  Fields fields(node, path);
  if (failed()) return fields;
  if (!node.IsMap()) {
    fail(node, path, "expected a map with keys " + join(allowed) + ", got " + describe(node));
    return fields;
  }
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) {
      fail(key, path.empty() ? "?" : path + ".?", "expected a key name, got " + describe(key));
      return fields;
    }
    const std::string& name = key.Scalar();
    const std::string key_path = fields.path_of(printable_excerpt(name));
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      fail(key, key_path, "unknown key (expected one of: " + join(allowed) + ")");
      return fields;
    }
    if (const YAML::Node* earlier = fields.find_key(name)) {
      fail(key, key_path,
           "appears twice (first at line " + std::to_string(earlier->Mark().line + 1) + ")");
      return fields;
    }
    fields.entries_.emplace_back(key, entry.second);
  }
  return fields;
}

Fields Reader::map(const Fields& parent, std::string_view key,
                   std::span<const std::string_view> allowed) {
  const YAML::Node* value = value_of(parent, key);
  if (value == nullptr) return Fields(YAML::Node(), parent.path_of(key));
  if (value->IsNull()) {
    fail(*parent.find_key(key), parent.path_of(key),
         "expected a map with keys " + join(allowed) + ", got nothing (null)");
    return Fields(YAML::Node(), parent.path_of(key));
  }
  return map(*value, parent.path_of(key), allowed);
}

const YAML::Node* Reader::value_of(const Fields& fields, std::string_view key) const {
  return failed() ? nullptr : fields.find(key);
}

void Reader::require(const Fields& fields, std::string_view key) {
  if (failed() || fields.has(key)) return;
  fail(fields.node(), fields.path_of(key), "required key is missing");
}

std::optional<double> Reader::number_node(const YAML::Node& node, const std::string& path,
                                          const Bound& bound, const YAML::Node* mark_at) {
  if (failed()) return std::nullopt;
  const YAML::Node& at = node.IsNull() && mark_at != nullptr ? *mark_at : node;
  if (!node.IsScalar() || !tagged_as_number(node)) {
    fail(at, path, "expected " + number_words(bound) + ", got " + describe(node));
    return std::nullopt;
  }
  const std::string& text = node.Scalar();
  if (is_non_finite_spelling(text)) {
    fail(at, path,
         "expected a finite number" + std::string(*bound.words ? " " : "") + bound.words +
             ", got " + describe(node));
    return std::nullopt;
  }
  if (!is_decimal_syntax(text)) {
    fail(at, path, "expected " + number_words(bound) + ", got " + describe(node));
    return std::nullopt;
  }
  const char* begin = text.data() + (text.front() == '+' ? 1 : 0);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    fail(at, path,
         "expected " + number_words(bound) + ", got " + describe(node) + " (out of range)");
    return std::nullopt;
  }
  if (!bound.contains(value)) {
    fail(at, path, "expected " + number_words(bound) + ", got " + describe(node));
    return std::nullopt;
  }
  return value;
}

std::optional<long long> Reader::integer_node(const YAML::Node& node, const std::string& path,
                                              long long lo, long long hi,
                                              const YAML::Node* mark_at) {
  if (failed()) return std::nullopt;
  const YAML::Node& at = node.IsNull() && mark_at != nullptr ? *mark_at : node;
  const std::string words = integer_words(lo, hi);
  if (!node.IsScalar() || !tagged_as_number(node) || !is_integer_syntax(node.Scalar())) {
    fail(at, path, "expected " + words + ", got " + describe(node));
    return std::nullopt;
  }
  const std::string& text = node.Scalar();
  const char* begin = text.data() + (text.front() == '+' ? 1 : 0);
  long long value = 0;
  const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && value > hi)) {
    fail(at, path,
         "expected " + words + ", got " + describe(node) + " (too large: at most " +
             std::to_string(hi) + ")");
    return std::nullopt;
  }
  if (ec != std::errc() || end != text.data() + text.size() || value < lo) {
    fail(at, path, "expected " + words + ", got " + describe(node));
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> Reader::string_node(const YAML::Node& node, const std::string& path,
                                               const YAML::Node* mark_at) {
  if (failed()) return std::nullopt;
  if (!node.IsScalar()) {
    fail(node.IsNull() && mark_at != nullptr ? *mark_at : node, path,
         "expected a text value, got " + describe(node));
    return std::nullopt;
  }
  return node.Scalar();
}

bool Reader::expect_list(const YAML::Node& node, const std::string& path, const char* of_what,
                         const YAML::Node* mark_at) {
  if (failed()) return false;
  if (!node.IsSequence()) {
    fail(node.IsNull() && mark_at != nullptr ? *mark_at : node, path,
         std::string("expected a list of ") + of_what + ", got " + describe(node));
    return false;
  }
  return true;
}

bool Reader::numbers_node(const YAML::Node& node, const std::string& path, const Bound& bound,
                          double* out, std::size_t count, const YAML::Node* mark_at) {
  if (failed()) return false;
  const std::string words = "a list of " + std::to_string(count) + " numbers" +
                            (*bound.words ? std::string(" ") + bound.words : std::string());
  if (!node.IsSequence() || node.size() != count) {
    fail(node.IsNull() && mark_at != nullptr ? *mark_at : node, path,
         "expected " + words + ", got " + describe(node));
    return false;
  }
  std::size_t index = 0;
  for (const YAML::Node& item : node) {
    const auto value = number_node(item, path + "[" + std::to_string(index) + "]", bound);
    if (!value) return false;
    out[index++] = *value;
  }
  return true;
}

std::optional<Vec3> Reader::vec3_node(const YAML::Node& node, const std::string& path,
                                      const Bound& bound, const YAML::Node* mark_at) {
  std::array<double, 3> v{};
  if (!numbers_node(node, path, bound, v.data(), v.size(), mark_at)) return std::nullopt;
  return Vec3(v[0], v[1], v[2]);
}

void Reader::number(const Fields& fields, std::string_view key, const Bound& bound, double& out) {
  if (const YAML::Node* node = value_of(fields, key)) {
    if (auto v = number_node(*node, fields.path_of(key), bound, fields.find_key(key))) out = *v;
  }
}

void Reader::number(const Fields& fields, std::string_view key, const Bound& bound,
                    std::optional<double>& out) {
  if (const YAML::Node* node = value_of(fields, key)) {
    if (auto v = number_node(*node, fields.path_of(key), bound, fields.find_key(key))) out = *v;
  }
}

void Reader::integer(const Fields& fields, std::string_view key, long long lo, long long hi,
                     int& out) {
  hi = std::min<long long>(hi, std::numeric_limits<int>::max());
  if (const YAML::Node* node = value_of(fields, key)) {
    if (auto v = integer_node(*node, fields.path_of(key), lo, hi, fields.find_key(key))) {
      out = int(*v);
    }
  }
}

void Reader::boolean(const Fields& fields, std::string_view key, bool& out) {
  const YAML::Node* node = value_of(fields, key);
  if (node == nullptr) return;
  if (node->IsScalar() && node->Tag() == kPlainTag) {
    const std::string& s = node->Scalar();
    if (s == "true" || s == "True" || s == "TRUE") {
      out = true;
      return;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      out = false;
      return;
    }
  }
  fail(node->IsNull() ? *fields.find_key(key) : *node, fields.path_of(key),
       "expected true or false, got " + describe(*node));
}

void Reader::string(const Fields& fields, std::string_view key, std::string& out) {
  if (const YAML::Node* node = value_of(fields, key)) {
    if (auto v = string_node(*node, fields.path_of(key), fields.find_key(key))) out = *v;
  }
}

void Reader::vec3(const Fields& fields, std::string_view key, const Bound& bound, Vec3& out) {
  if (const YAML::Node* node = value_of(fields, key)) {
    if (auto v = vec3_node(*node, fields.path_of(key), bound, fields.find_key(key))) out = *v;
  }
}

}  // namespace corridor::yaml
