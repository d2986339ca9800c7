// Plan files: the corridor-plan/1 JSON of docs/formats.md, written so that reading it back gives the
// same doubles (shortest round-trip form) and the same bytes for the same plan.
//
// The reader is strict like the scenario reader: unknown keys, wrong types, matrices that are
// not 6 x 6, P or E that is not a covariance (symmetric positive semi-definite within 1e-9 of its
// largest entry / eigenvalue), node indices outside [0, 2^31), non-finite numbers and unknown
// modes are refused with one message naming the file and the key; files above 64 MiB or nested
// deeper than 32 levels are refused before they are parsed.
#pragma once

#include <string>

#include "corridor/core/result.h"
#include "corridor/search/plan.h"

namespace corridor {

inline constexpr const char* kPlanFormat = "corridor-plan/1";

struct PlanWriteOptions {
  // `stats.time_ms` is the one number that measures the machine rather than the plan; it is
  // written as 0 unless asked for, so that the same input writes the same bytes.
  bool record_time = false;
};

// The plan as JSON text (two-space indentation, keys in docs/formats.md order, a final newline).
std::string plan_to_json(const Plan& plan, const PlanWriteOptions& options = {});
Status write_plan(const Plan& plan, const std::string& path, const PlanWriteOptions& options = {});

Result<Plan> parse_plan(const std::string& json_text, const std::string& source);
Result<Plan> read_plan(const std::string& path);

}  // namespace corridor
