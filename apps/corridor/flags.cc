#include "flags.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "corridor/core/text.h"

namespace corridor::app {
namespace {

std::string got(const std::string& text) { return ", got '" + escaped_excerpt(text, 40) + "'"; }

std::string format_limit(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return text;
}

}  // namespace

CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string words =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, words](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (!digits || ec != std::errc() || ptr != end || value < lo || value > hi) {
          return "expected " + words + got(text);
        }
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator number_in(double lo, double hi) {
  const std::string words = "a number in [" + format_limit(lo) + ", " + format_limit(hi) + "]";
  return CLI::Validator(
      [lo, hi, words](std::string& text) -> std::string {
        double value = 0.0;
        const char* end = text.data() + text.size();
        const char* begin = text.data() + (!text.empty() && text.front() == '+' ? 1 : 0);
        const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
        if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value) ||
            value < lo || value > hi) {
          return "expected " + words + got(text);
        }
        return {};
      },
      "NUMBER in [" + format_limit(lo) + ", " + format_limit(hi) + "]");
}

std::string one_line(const std::string& message) {
  std::string out;
  for (const char c : message) {
    if (c == '\n') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

void add_search_flags(CLI::App& command, SearchFlags& flags) {
  command
      .add_option("--search", flags.search,
                  "single: the paper's one label per state; pareto: every non-dominated label "
                  "(exact under the model, docs/model.md)")
      ->check(CLI::IsMember({"single", "pareto"}))
      ->capture_default_str();
  command
      .add_option("--pareto-epsilon", flags.pareto_epsilon,
                  "Pareto search: also drop labels within this relative cost of one with no "
                  "larger covariance (bounds labels per state; 0: exact)")
      ->check(number_in(0.0, 1e6))
      ->capture_default_str();
  command
      .add_option("--pareto-max-labels", flags.pareto_max_labels,
                  "Pareto search: at most this many labels per state, the cheapest kept (0: no cap; "
                  "exact only while no state reaches it, docs/model.md)")
      ->capture_default_str();
  command
      .add_option("--risk", flags.risk,
                  "Bound the probability that a flight touches an obstacle by R, 0 < R < 1 "
                  "(on top of the 2-sigma test; docs/risk.md)")
      ->check(number_in(1e-12, 0.999999));
}

void apply_search_flags(const SearchFlags& flags, PlannerOptions& options) {
  options.search = parse_search_kind(flags.search).value_or(SearchKind::kSingle);
  options.pareto_epsilon = flags.pareto_epsilon;
  options.pareto_max_labels = flags.pareto_max_labels;
  if (flags.risk > 0.0) options.risk = flags.risk;
}

}  // namespace corridor::app
