// Private to the search module: the multi-label search (issue 17, docs/model.md section 8a) and
// the chance-constrained search, the driver of search_driver.h (the single-label search's:
// same states, lazy moves, evaluator and checks) over a label store of their own:
//  - search kPareto: a state keeps every label no other label there dominates (cost, risk and
//    the joint covariance in the semidefinite order), optionally epsilon-dominance in the cost;
//  - search kSingle with a risk limit: one label per state (the cheapest), and edges whose
//    accumulated risk bound passes the limit are not taken.
// The single-label search without a risk limit keeps planner.cc's store, whose plans keep their
// bytes.
#pragma once

#include "corridor/search/cost_to_go.h"
#include "corridor/search/planner.h"

namespace corridor::internal {

template <int N>
void run_label_search(const PlanningContext& context, const PlannerOptions& options,
                      const ModeSet& modes, const CostToGo& cost_to_go, NodeId start, NodeId goal,
                      SearchResult& result);

extern template void run_label_search<6>(const PlanningContext&, const PlannerOptions&,
                                         const ModeSet&, const CostToGo&, NodeId, NodeId,
                                         SearchResult&);
extern template void run_label_search<9>(const PlanningContext&, const PlannerOptions&,
                                         const ModeSet&, const CostToGo&, NodeId, NodeId,
                                         SearchResult&);

}  // namespace corridor::internal
