corridor_add_test(guidance_test
  SOURCES guidance_test.cc
  DEPENDS corridor::guidance)
