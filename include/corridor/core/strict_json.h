// Strict reading of a parsed JSON document (docs/cli.md, "Messages"): every accessor checks the
// value's type, and the first failure becomes the reader's one message
// "SOURCE: key 'PATH': expected WHAT" (later failures are dropped, so a caller may read on and
// check `failed()` once). The plan reader (io/plan_io.h) and the event-file reader
// (pipeline/observation.h) share it, so both name keys and expectations in the same words.
//
// `Json` is any nlohmann::basic_json (json, ordered_json): the template asks only for its
// interface, so core itself does not depend on nlohmann-json.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "corridor/core/text.h"
#include "corridor/core/types.h"

namespace corridor {

// The message of a document nlohmann-json cannot parse ("[json.exception.out_of_range.406]
// number overflow ..."): "SOURCE: not valid JSON: WHY", the library's bracketed name dropped.
inline std::string not_valid_json(const std::string& source, std::string_view what) {
  const std::size_t why = what.find("] ");
  return source + ": not valid JSON: " +
         escaped_excerpt(why == std::string_view::npos ? what : what.substr(why + 2), 200);
}

template <class Json>
class StrictJsonReader {
 public:
  // `source` starts every message: the file's path, or the name a caller gives a text.
  explicit StrictJsonReader(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  // Records "SOURCE: key 'KEY': expected EXPECTED" unless a failure came first.
  void fail(const std::string& key, const std::string& expected) {
    if (error_.empty()) error_ = source_ + ": key '" + key + "': expected " + expected;
  }

  // "where.key", or "key" at the top level (`where` empty).
  static std::string join(const std::string& where, std::string_view key) {
    return where.empty() ? std::string(key) : where + "." + std::string(key);
  }

  // Refuses the keys of `object` outside `allowed` (named escaped: a key is the file's text).
  void only_keys(const Json& object, const std::string& where,
                 std::initializer_list<std::string_view> allowed) {
    only_keys(object, where, std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  void only_keys(const Json& object, const std::string& where,
                 std::span<const std::string_view> allowed) {
    for (const auto& item : object.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
        fail(join(where, escaped_excerpt(item.key(), 40)), "no such key (unknown key)");
      }
    }
  }

  // Whether `value` is an object (else a failure, "an object"); its keys outside `allowed` are
  // refused.
  bool object(const Json& value, const std::string& where,
              std::initializer_list<std::string_view> allowed) {
    return object(value, where, std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  bool object(const Json& value, const std::string& where,
              std::span<const std::string_view> allowed) {
    if (!value.is_object()) {
      fail(where, "an object");
      return false;
    }
    only_keys(value, where, allowed);
    return true;
  }

  // The value of `key` in `object`, or null (a failure when `required`).
  const Json* member(const Json& object, const std::string& where, const char* key,
                     bool required = true) {
    const auto it = object.find(key);
    if (it != object.end()) return &*it;
    if (required) fail(join(where, key), "a value (missing required key)");
    return nullptr;
  }

  // The accessors take the value (null: nothing to read, no failure) and its key path for the
  // message, and return a zero value after a failure.
  double number(const Json* v, const std::string& key) {
    if (v == nullptr) return 0.0;
    if (!v->is_number()) {
      fail(key, "a number");
      return 0.0;
    }
    const double x = v->template get<double>();
    if (!std::isfinite(x)) fail(key, "a finite number");
    return x;
  }

  std::uint64_t count(const Json* v, const std::string& key) {
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned()) {
      fail(key, "a non-negative integer");
      return 0;
    }
    return v->template get<std::uint64_t>();
  }

  // A string without control characters: echoed to a terminal, an ESC could rewrite it.
  std::string text(const Json* v, const std::string& key) {
    if (v == nullptr) return {};
    if (!v->is_string()) {
      fail(key, "a string");
      return {};
    }
    std::string out = v->template get<std::string>();
    if (std::any_of(out.begin(), out.end(),
                    [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
      fail(key, "text without control characters, got \"" + escaped_excerpt(out, 40) + "\"");
    }
    return out;
  }

  // The list `v` of exactly values.size() numbers into `values`, each named "key[i]"; a list of
  // another size or a non-list is a failure saying `expected` ("a list of 3 numbers"). False when
  // `v` is null (nothing read) or not such a list (`values` unchanged).
  bool numbers(const Json* v, const std::string& key, std::span<double> values,
               const std::string& expected) {
    if (v == nullptr) return false;
    if (!v->is_array() || v->size() != values.size()) {
      fail(key, expected);
      return false;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = number(&(*v)[i], key + "[" + std::to_string(i) + "]");
    }
    return true;
  }

  // [x, y, z]; `expected` says what the list is ("a list of 3 numbers (metres)").
  Vec3 vec3(const Json* v, const std::string& key,
            const std::string& expected = "a list of 3 numbers") {
    Vec3 out = Vec3::Zero();
    numbers(v, key, std::span<double>(out.data(), 3), expected);
    return out;
  }

 private:
  std::string source_;
  std::string error_;
};

}  // namespace corridor
