// Plan files: the corridor-plan/1 JSON of FORMATS.md, written so that reading it back gives the
// same doubles (shortest round-trip form) and the same bytes for the same plan.
//
// The reader is strict like the scenario reader: unknown keys, wrong types, matrices that are
// not 6 x 6, non-finite numbers and unknown modes are refused with one message naming the file
// and the key.
#pragma once

#include <string>

#include "corridor/core/result.h"
#include "corridor/search/plan.h"

namespace corridor {

inline constexpr const char* kPlanFormat = "corridor-plan/1";

// The plan as JSON text (two-space indentation, keys in FORMATS.md order, a final newline).
std::string plan_to_json(const Plan& plan);
Status write_plan(const Plan& plan, const std::string& path);

Result<Plan> parse_plan(const std::string& json_text, const std::string& source);
Result<Plan> read_plan(const std::string& path);

}  // namespace corridor
