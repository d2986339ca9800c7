corridor_add_test(core_test
  SOURCES modes_test.cc progress_test.cc stop_test.cc
  DEPENDS corridor::core Threads::Threads)
