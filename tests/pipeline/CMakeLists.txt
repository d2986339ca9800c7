# SessionOptions: injected safety test and cost objective, validate, create (issue 15).
corridor_add_test(pipeline_test
  SOURCES session_options_test.cc
  DEPENDS corridor::pipeline)

# Every scenario under scenarios/ loads and has posable endpoints.
corridor_add_test(pipeline_shipped_scenarios_test
  SOURCES shipped_scenarios_test.cc
  DEPENDS corridor::pipeline corridor::io)

corridor_add_test(pipeline_replan_test
  SOURCES replan_test.cc observation_test.cc
  DEPENDS corridor::pipeline corridor::io corridor::simulation)
# The event-aware cost-to-go of a replan (its private header, src/pipeline/drift_bound.h).
corridor_add_test(pipeline_drift_bound_test
  SOURCES drift_bound_test.cc
  DEPENDS corridor::pipeline corridor::io)
target_include_directories(pipeline_drift_bound_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The replan with a deadline: anytime passes, their factor, the fallback, determinism.
corridor_add_test(pipeline_replan_deadline_test
  SOURCES replan_deadline_test.cc
  DEPENDS corridor::pipeline corridor::io)
# The set-up's memory per node against kApproxSessionBytesPerNode (issue 16): its own binary, so
# that its counting operator new sees every allocation and no other test's.
corridor_add_test(pipeline_memory_per_node_test
  SOURCES memory_per_node_test.cc
  DEPENDS corridor::pipeline corridor::io)
