#include "progress_display.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace corridor::app {

std::string format_duration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  }
  return text;
}

std::string progress_text(const Progress& p) {
  std::string text;
  char buffer[64];
  if (p.total > 0) {
    std::snprintf(buffer, sizeof buffer, "%llu/%llu runs", static_cast<unsigned long long>(p.done),
                  static_cast<unsigned long long>(p.total));
    text += buffer;
  }
  if (p.expansions > 0) {
    if (!text.empty()) text += " · ";
    if (p.expansions >= 1'000'000) {
      std::snprintf(buffer, sizeof buffer, "%.2f M expansions", double(p.expansions) / 1e6);
    } else {
      std::snprintf(buffer, sizeof buffer, "%llu expansions",
                    static_cast<unsigned long long>(p.expansions));
    }
    text += buffer;
  }
  if (!text.empty()) text += " · ";
  text += format_duration(p.elapsed_s) + " elapsed";
  if (const double left = p.estimated_remaining_s(); left >= 0.0 && p.done < p.total) {
    text += " · ~" + format_duration(left) + " left";
  }
  return text;
}

TerminalProgress::TerminalProgress(std::string label, bool quiet, double delay_s)
    : label_(std::move(label)), enabled_(!quiet && isatty(STDERR_FILENO) == 1), delay_s_(delay_s) {}

TerminalProgress::~TerminalProgress() { clear(); }

ProgressCallback TerminalProgress::callback() {
  if (!enabled_) return {};
  return [this](const Progress& p) { update(p); };
}

void TerminalProgress::update(const Progress& p) {
  if (!enabled_ || p.elapsed_s < delay_s_) return;
  const std::lock_guard lock(mutex_);
  std::string line = label_ + ": ";
  // "corridor bench: 3/40 runs", "corridor simulate: baseline 120/500 runs"
  const bool named = label_.size() >= p.stage.size() &&
                     label_.compare(label_.size() - p.stage.size(), p.stage.size(), p.stage) == 0;
  if (!named) line += p.stage + " ";
  line += progress_text(p);
  // \r and erase-to-end-of-line: the line is redrawn in place.
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  shown_ = std::move(line);
}

void TerminalProgress::print_line(const std::string& line) {
  const std::lock_guard lock(mutex_);
  if (!shown_.empty()) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", line.c_str());
  if (!shown_.empty()) std::fprintf(stderr, "%s", shown_.c_str());
  std::fflush(stderr);
}

void TerminalProgress::clear() {
  const std::lock_guard lock(mutex_);
  if (shown_.empty()) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_.clear();
}

}  // namespace corridor::app
