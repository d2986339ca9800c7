// Progress on the terminal: one line on stderr, redrawn in place, for the library's progress
// callbacks (corridor/core/progress.h). Shown only when stderr is a terminal and the user did
// not ask for --quiet; otherwise every call does nothing, so redirected output stays clean.
#pragma once

#include <mutex>
#include <string>

#include "corridor/core/progress.h"

namespace corridor::app {

class TerminalProgress {
 public:
  // `label` starts the line ("bench", "simulate"); nothing is drawn before `delay_s` has
  // passed (a plan shows progress only when it takes longer than a second).
  TerminalProgress(std::string label, bool quiet, double delay_s = 0.0);
  ~TerminalProgress();  // clears the line
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  bool enabled() const { return enabled_; }
  // A callback drawing into this display (empty when disabled, so that the library skips it).
  ProgressCallback callback();
  void update(const Progress& progress);
  // Prints a permanent line to stderr without tearing the progress line.
  void print_line(const std::string& line);
  // Clears the progress line (before the command prints its results).
  void clear();

 private:
  std::string label_;
  bool enabled_ = false;
  double delay_s_ = 0.0;
  std::string shown_;  // the line on screen, empty when none
  std::mutex mutex_;
};

// "1:05" or "1:02:05" for seconds.
std::string format_duration(double seconds);
// The text of a progress line (without the label), e.g. "12/40 runs · 1.2 M expansions · 0:42
// elapsed · ~1:10 left".
std::string progress_text(const Progress& progress);

}  // namespace corridor::app
