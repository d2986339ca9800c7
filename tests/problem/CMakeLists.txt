# validate(const Scenario&) against the reader's messages (issue 15).
corridor_add_test(problem_test
  SOURCES validate_test.cc
  DEPENDS corridor::problem corridor::io)
