# End-to-end tests of the `corridor` command line (issue 7): exit codes, one-line messages naming
# the file, limits with partial results, Ctrl-C and byte-identical outputs. Each case is a
# function of cli_test.sh, run with bash in its own folder of the build tree.
if(NOT TARGET corridor)  # CORRIDOR_BUILD_APPS=OFF
  return()
endif()
set(CLI_CASES
  CliIo.BadScenarios
  CliIo.OccupiedStartOrGoal
  CliIo.MaxNodesRefusalSaysNodesLimitAndMemory
  CliIo.BadPlans
  CliMovingAi.BadFiles
  CliMovingAi.Limits
  CliPlan.LimitsWritePartialPlans
  CliBench.BudgetExitsThree
  CliBench.CompareParetoRefusesWhatItCannotCompare
  CliPlan.CtrlCStopsCleanlyWithAPartialPlan
  CliPlan.SameBytesForAnyThreadCount
  CliSimulate.LimitsWritePartialReports
  CliSimulate.CtrlCStopsCleanlyWithAPartialReport
  CliSimulate.SameBytesForAnyThreadCount
  CliIssue12.UnsafeParametersAreRefusedNotPlanned
  CliIssue12.OutputsStayInTheirFolder
  CliIssue12.OutputsAreAtomicAndNeverOverwriteInputs
  CliIssue12.NonRegularInputsAreRefusedAtOnce
  CliIssue12.EveryFlagIsRangeChecked
  CliIssue12.SetupLargeInputsAreCappedBeforeTheSetUp
  CliIssue12.BenchInterruptedLeavesWhatItDidNotProduce
  CliIssue12.SetUpStopsAtTheTimeLimitAndCtrlC
  CliIssue12.OutOfMemoryWritesTheStatus
  CliIssue12.CityMissionAndViewFilesFollowTheFileRules
  CliView.BadInputsWriteNothing
  CliProgress.NothingWhenStderrIsNotATerminal
  CliProgress.OnATerminalRedrawnInPlace)
foreach(case IN LISTS CLI_CASES)
  add_test(NAME ${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE:corridor>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(${case} PROPERTIES TIMEOUT 120)
endforeach()


# Issue 18: `corridor replan` and `corridor simulate --events` (tests/apps/replan_cli_test.sh).
foreach(case CliReplan.BadInputsOneMessage CliReplan.NewPlanIsAcceptedEverywhere
             CliReplan.DeadlineAnswersWithFactorOrFallback)
  add_test(NAME ${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replan_cli_test.sh ${case} $<TARGET_FILE:corridor>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(${case} PROPERTIES TIMEOUT 120)
endforeach()
