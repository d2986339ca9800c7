// libFuzzer target: the plan reader, and the writer on what it read.
//
// Any input must give a Plan or an Error, never a crash, an escaped exception or a sanitizer
// report. A plan that reads must survive the round trip the format promises (plan_io.h: the
// shortest round-trip form, the same bytes for the same plan): writing it, reading that back
// and writing again gives the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "corridor/io/plan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const corridor::Result<corridor::Plan> plan = corridor::parse_plan(text, "<fuzz>");
  if (!plan) {
    if (plan.error().message.find("<fuzz>") == std::string::npos) __builtin_trap();
    return 0;
  }
  const corridor::PlanWriteOptions options{.record_time = true};
  const std::string written = corridor::plan_to_json(*plan, options);
  const corridor::Result<corridor::Plan> again = corridor::parse_plan(written, "<fuzz-again>");
  if (!again) __builtin_trap();  // the writer wrote something its own reader refuses
  if (corridor::plan_to_json(*again, options) != written) __builtin_trap();
  return 0;
}
